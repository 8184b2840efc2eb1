task: sphere
archive: {type: cvt}
archive.type: grid
