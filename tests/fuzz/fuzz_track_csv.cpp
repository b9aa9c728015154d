// The TUMFTM race-track CSV reader.
#include "fuzz_support.hpp"
#include "tentacles/formats/scenario_reader.hpp"
#include "tentacles/formats/track_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tentacles;
  return fuzz::accept_input_errors([&] {
    const Road r = read_track_csv(fuzz::as_file(data, size, "track.csv"));
    World w;
    w.has_road = true;
    w.road = r;
    validate(w);
  });
}
