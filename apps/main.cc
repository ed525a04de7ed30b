// irslam: the command-line program (SPEC §8). Placeholder until the app lands.
#include <cstdio>
int main() { std::puts("irslam: not yet"); return 1; }
