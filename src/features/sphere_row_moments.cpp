#include "pcl_greenseg/features/sphere_row_moments.h"

#include <cstring>

namespace pcl_greenseg {

namespace {

using Lanes = float __attribute__((vector_size(32)));
using Mask = int __attribute__((vector_size(32)));

}  // namespace

// Built twice, for AVX2 and for the baseline x86-64 (two SSE halves), chosen at load time:
// the library stays portable and the sphere, the box path's main cost, runs eight wide where
// the CPU can.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
void SphereRowMoments::addRuns(const float* x, const float* y, const float* z, const Run* runs,
                               int run_count, float cx, float cy, float cz, float r2) {
  Lanes acc[kChannels];
  for (int c = 0; c < kChannels; ++c) std::memcpy(&acc[c], lanes[c], sizeof(Lanes));
  const Lanes one = {1, 1, 1, 1, 1, 1, 1, 1};
  const Mask lane = {0, 1, 2, 3, 4, 5, 6, 7};
  for (int run = 0; run < run_count; ++run) {
    const float* rx = x + runs[run].at;
    const float* ry = y + runs[run].at;
    const float* rz = z + runs[run].at;
    const int count = runs[run].count;
    for (int k = 0; k < count; k += kLanes) {
      // The last vector reads up to seven floats past the run (the copies are padded): the
      // lanes beyond it are masked out.
      Lanes dx, dy, dz;
      std::memcpy(&dx, rx + k, sizeof(Lanes));
      std::memcpy(&dy, ry + k, sizeof(Lanes));
      std::memcpy(&dz, rz + k, sizeof(Lanes));
      dx -= cx;
      dy -= cy;
      dz -= cz;
      const Mask inside = ((dx * dx + dy * dy + dz * dz) < r2) & (lane < count - k);  // Eq. 10
      dx = (Lanes)((Mask)dx & inside);
      dy = (Lanes)((Mask)dy & inside);
      dz = (Lanes)((Mask)dz & inside);
      acc[0] += (Lanes)((Mask)one & inside);
      acc[1] += dx, acc[2] += dy, acc[3] += dz;
      acc[4] += dx * dx, acc[5] += dx * dy, acc[6] += dx * dz;
      acc[7] += dy * dy, acc[8] += dy * dz, acc[9] += dz * dz;
    }
  }
  for (int c = 0; c < kChannels; ++c) std::memcpy(lanes[c], &acc[c], sizeof(acc[c]));
}

void SphereRowMoments::total(double (&sums)[kChannels]) const {
  for (int c = 0; c < kChannels; ++c) {
    double sum = 0.0;
    for (int l = 0; l < kLanes; ++l) sum += lanes[c][l];
    sums[c] = sum;
  }
}

}  // namespace pcl_greenseg
