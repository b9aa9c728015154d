// The scenario JSON loader (strict keys, duplicate keys, JSON pointers in errors).
#include "fuzz_support.hpp"
#include "tentacles/formats/scenario_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tentacles;
  return fuzz::accept_input_errors([&] {
    SimConfig cfg;
    const Scenario s =
        parse_scenario(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json", cfg,
                       fuzz::scratch(""), fuzz::scratch("no_data_root").string());
    validate(cfg);
    validate(s.world);
  });
}
