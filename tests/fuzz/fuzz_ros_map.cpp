// The ROS map_server reader: the YAML (with a valid image beside it) and the PGM/PNG images.
// The first byte picks what the rest of the input is: 0 a YAML file, 1 a PGM, 2 a PNG.
#include "fuzz_support.hpp"
#include "tentacles/perception/ros_map.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tentacles;
  if (size < 1) return 0;
  static const bool image_ready = [] {
    std::ofstream(fuzz::scratch("map.pgm"), std::ios::binary) << "P5\n4 3\n255\n"
                                                              << std::string(12, '\xfe');
    return true;
  }();
  (void)image_ready;
  const int kind = data[0] % 3;
  return fuzz::accept_input_errors([&] {
    if (kind == 0)
      (void)load_ros_map(fuzz::as_file(data + 1, size - 1, "map.yaml"));
    else
      (void)read_grey_image(fuzz::as_file(data + 1, size - 1, kind == 1 ? "img.pgm" : "img.png"));
  });
}
