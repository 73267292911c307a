// Configure-time probe (CMakeLists.txt, QUADTUNE_ARCH=auto): prints the best x86-64 level this
// CPU runs, x86-64-v4 (AVX-512 F, BW, CD, DQ, VL) or x86-64-v3 (AVX2), or nothing below that.
#include <cstdio>

int main() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("x86-64-v4")) {
    std::puts("x86-64-v4");
  } else if (__builtin_cpu_supports("x86-64-v3")) {
    std::puts("x86-64-v3");
  }
  return 0;
}
