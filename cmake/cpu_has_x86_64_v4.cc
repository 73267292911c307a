// Configure-time probe (CMakeLists.txt, QUADTUNE_ARCH=auto): exits 0 when this CPU runs
// x86-64-v4 code (AVX-512 F, BW, CD, DQ, VL).
int main() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("x86-64-v4") ? 0 : 1;
}
