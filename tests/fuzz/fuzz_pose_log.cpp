// The own-UAV pose log (lib/vision/pose_log.hpp); an accepted log keeps its
// promises: rows, finite times that increase, finite positions, unit
// attitudes, and a pose interpolated between any two of its rows.

#include <cmath>

#include "fuzz_support.hpp"
#include "vision/pose_log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using tsp::fuzz::expect;
  tsp::fuzz::allow_input_errors([&] {
    const tsp::vision::PoseLog log =
        tsp::vision::parse_pose_log(tsp::fuzz::text_of(data, size), "pose.csv");
    expect(!log.rows.empty(), "rows");
    for (std::size_t i = 0; i < log.rows.size(); ++i) {
      const tsp::vision::BodyPose& p = log.rows[i];
      expect(std::isfinite(p.t) && (i == 0 || p.t > log.rows[i - 1].t), "increasing times");
      expect(p.position.allFinite(), "a finite position");
      expect(std::abs(p.attitude.norm() - 1.0) < 1e-6, "a unit attitude");
      if (i > 0) {
        const double mid = 0.5 * log.rows[i - 1].t + 0.5 * p.t;  // no overflow at 1e308
        const auto between = tsp::vision::interpolate(log, mid);
        expect(between.has_value(), "a pose inside the log's span");
        expect(between->position.allFinite() && between->attitude.coeffs().allFinite(),
               "a finite interpolated pose");
      }
    }
  });
  return 0;
}
