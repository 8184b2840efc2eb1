// Placeholder entry point until the CLI subcommands land.
#include <cstdio>
int main() { std::puts("mixme"); return 0; }
