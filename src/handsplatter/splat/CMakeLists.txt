hs_library(splat
  SOURCES view.cc rasterize.cc reference.cc random_splats.cc ssim.cc
          cloud_ops.cc adam.cc densify.cc dataset.cc init.cc trainer.cc metrics.cc geometry.cc
  DEPS hs::core hs::io)
# Without AVX-512 (the portable build) GCC and clang note that passing or returning blend.h's
# 64-byte vectors by value has another ABI than with AVX-512. They never leave this library's
# own translation units (no header of its interface takes or returns one), so no two ABIs meet.
target_compile_options(hs_splat PRIVATE -Wno-psabi)

hs_test(rasterize SOURCES rasterize_test.cc DEPS hs::splat TSAN)
hs_test(ssim SOURCES ssim_test.cc DEPS hs::splat)
hs_test(trainer SOURCES trainer_test.cc DEPS hs::splat)
hs_test(geometry SOURCES geometry_test.cc DEPS hs::splat)
hs_test(ply_order SOURCES ply_order_test.cc DEPS hs::splat)
