// The KITTI and nuScenes point-cloud readers and the grid they build. The first byte picks the
// format.
#include "fuzz_support.hpp"
#include "tentacles/perception/point_cloud.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tentacles;
  if (size < 1) return 0;
  const CloudFormat f = data[0] % 2 ? CloudFormat::kitti : CloudFormat::nuscenes;
  return fuzz::accept_input_errors([&] {
    const PointCloud c = read_point_cloud(fuzz::as_file(data + 1, size - 1, "cloud.bin"), f);
    (void)cloud_to_grid(c, GridSpec::ego_centred(64, 64, 0.5), default_cloud_params(f));
  });
}
