#pragma once
// The AVX-512 minimum image of scaled separations, |ds| < 1.5 (positions are wrapped), shared by the
// force loop (pair_forces.cpp) and the list build (neighbor_list.cpp): ds -> ds - 1 above 0.5,
// ds + 1 below -0.5 - the same values as the scalar loops' ds -= (ds > 0.5) - (ds < -0.5).
#include "simd_target.hpp"

#if defined(FL_MULTI_TARGET)
// GCC 12's AVX-512 intrinsics start from _mm512_undefined_pd(): a known false -Wmaybe-uninitialized
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop

namespace fl::granular {
FL_TARGET_AVX512 [[gnu::always_inline]] inline __m512d min_image(__m512d v) {
  const __m512d one = _mm512_set1_pd(1.0);
  v = _mm512_mask_sub_pd(v, _mm512_cmp_pd_mask(v, _mm512_set1_pd(0.5), _CMP_GT_OQ), v, one);
  return _mm512_mask_add_pd(v, _mm512_cmp_pd_mask(v, _mm512_set1_pd(-0.5), _CMP_LT_OQ), v, one);
}
}  // namespace fl::granular
#endif
