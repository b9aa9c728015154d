// The CommonRoad 2020a importer.
#include "fuzz_support.hpp"
#include "tentacles/formats/commonroad.hpp"
#include "tentacles/sim/rasterize.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tentacles;
  return fuzz::accept_input_errors([&] {
    const Scenario s =
        parse_commonroad(std::string(reinterpret_cast<const char*>(data), size), "fuzz.xml");
    // The imported world must rasterise: an ego grid at the initial state.
    (void)rasterize(s.world.at(0.0), {s.ego.x, s.ego.y, s.ego.psi},
                    GridSpec::ego_centred(64, 64, 0.5));
  });
}
