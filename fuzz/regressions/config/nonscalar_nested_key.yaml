archive: {{a: 1}: 2}
