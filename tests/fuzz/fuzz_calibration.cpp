// The camera calibration reader (read_calibration, lib/vision/camera.hpp),
// through OpenCV's FileStorage: it reads files, so the input is written to
// one first. An accepted calibration keeps its promises: a finite K with
// positive focal lengths and K(2,2) = 1, a distortion count OpenCV knows,
// a positive image size.

#include <cmath>

#include "fuzz_support.hpp"
#include "vision/camera.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using tsp::fuzz::expect;
  const std::filesystem::path file = tsp::fuzz::scratch_dir() / "calib.yaml";
  tsp::fuzz::write_file(file, tsp::fuzz::text_of(data, size));
  tsp::fuzz::allow_input_errors([&] {
    const tsp::vision::CameraModel cam = tsp::vision::read_calibration(file);
    expect(std::isfinite(cam.K(0, 0)) && std::isfinite(cam.K(1, 1)) && cam.K(0, 0) > 0 &&
               cam.K(1, 1) > 0 && cam.K(2, 2) == 1.0,
           "a finite K with positive focal lengths");
    const std::size_t n = cam.distortion.size();
    expect(n == 0 || n == 4 || n == 5 || n == 8 || n == 12 || n == 14, "a distortion count");
    expect(cam.size.width > 0 && cam.size.height > 0, "a positive image size");
  });
  return 0;
}
