#include "tentacles/perception/ros_map.hpp"

#include <png.h>
#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cstring>
#include <memory>
#include <set>

#include "tentacles/base/error.hpp"
#include "tentacles/base/io.hpp"

namespace tentacles {
namespace {

constexpr std::size_t kMaxImageBytes = std::size_t(1) << 30;

[[noreturn]] void image_error(const std::filesystem::path& path, const std::string& what) {
  throw InputError(path.string() + ": " + what);
}

GreyImage read_pgm(const std::filesystem::path& path, const std::string& data) {
  std::size_t pos = 2;
  // Header tokens are separated by whitespace; '#' starts a comment up to the end of the line.
  auto next_int = [&](const char* name) -> long {
    while (pos < data.size()) {
      if (std::isspace(static_cast<unsigned char>(data[pos])))
        ++pos;
      else if (data[pos] == '#')
        while (pos < data.size() && data[pos] != '\n') ++pos;
      else
        break;
    }
    const std::size_t start = pos;
    while (pos < data.size() && std::isdigit(static_cast<unsigned char>(data[pos]))) ++pos;
    if (pos == start || pos - start > 9)
      image_error(path,
                  std::string("PGM header: bad ") + name + " at byte " + std::to_string(start));
    return std::stol(data.substr(start, pos - start));
  };
  const bool binary = data[1] == '5';
  const long w = next_int("width"), h = next_int("height"), maxval = next_int("maxval");
  if (w < 1 || h < 1)
    image_error(path,
                "PGM size " + std::to_string(w) + " x " + std::to_string(h) + " must be positive");
  if (static_cast<std::size_t>(w) * h > kMaxGridCells)
    image_error(path, "PGM size " + std::to_string(w) + " x " + std::to_string(h) + " exceeds " +
                          std::to_string(kMaxGridCells) + " pixels");
  if (maxval < 1 || maxval > 65535)
    image_error(path, "PGM maxval = " + std::to_string(maxval) + " must be in [1, 65535]");
  GreyImage img{static_cast<int>(w), static_cast<int>(h), static_cast<int>(maxval), {}};
  const std::size_t n = static_cast<std::size_t>(w) * h;
  img.values.resize(n);
  if (binary) {
    ++pos;  // the single whitespace byte after maxval
    const std::size_t bpp = maxval > 255 ? 2 : 1;
    if (data.size() < pos + n * bpp)
      image_error(path, "truncated: " + std::to_string(data.size() - std::min(data.size(), pos)) +
                            " bytes of pixel data, expected " + std::to_string(n * bpp));
    for (std::size_t i = 0; i < n; ++i) {
      const auto* b = reinterpret_cast<const unsigned char*>(data.data() + pos + i * bpp);
      const long v = bpp == 2 ? (b[0] << 8 | b[1]) : b[0];
      if (v > maxval)
        image_error(path,
                    "pixel " + std::to_string(i) + " = " + std::to_string(v) + " exceeds maxval");
      img.values[i] = static_cast<std::uint16_t>(v);
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      const long v = next_int("pixel");
      if (v > maxval)
        image_error(path,
                    "pixel " + std::to_string(i) + " = " + std::to_string(v) + " exceeds maxval");
      img.values[i] = static_cast<std::uint16_t>(v);
    }
  }
  return img;
}

GreyImage read_png(const std::filesystem::path& path, const std::string& data) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&image, data.data(), data.size()))
    image_error(path, std::string("PNG: ") + image.message);
  if (static_cast<std::size_t>(image.width) * image.height > kMaxGridCells) {
    png_image_free(&image);
    image_error(path, "PNG size " + std::to_string(image.width) + " x " +
                          std::to_string(image.height) + " exceeds " +
                          std::to_string(kMaxGridCells) + " pixels");
  }
  image.format = PNG_FORMAT_GA;  // grey and alpha; the alpha channel is ignored
  // Left uninitialised: libpng writes every byte (zeroing a 4000² GA image cost as much as
  // decoding).
  const std::unique_ptr<png_byte[]> buf(new png_byte[PNG_IMAGE_SIZE(image)]);
  if (!png_image_finish_read(&image, nullptr, buf.get(), 0, nullptr)) {
    const std::string msg = image.message;
    png_image_free(&image);
    image_error(path, "PNG: " + msg);
  }
  GreyImage img{static_cast<int>(image.width), static_cast<int>(image.height), 255, {}};
  img.values.resize(static_cast<std::size_t>(img.width) * img.height);
  for (std::size_t i = 0; i < img.values.size(); ++i) img.values[i] = buf[2 * i];
  return img;
}

struct Thresholds {
  bool negate{false};
  double occupied{0.65};
  double free{0.196};
};

OccupancyGrid to_grid(const GreyImage& img, const GridSpec& spec_in, const Thresholds& t) {
  GridSpec spec = spec_in;
  spec.nx = img.width;
  spec.ny = img.height;
  // A cell depends on its pixel's value alone: one lookup per value the image can hold.
  std::vector<Cell> cell_of(static_cast<std::size_t>(img.maxval) + 1);
  for (std::size_t value = 0; value < cell_of.size(); ++value) {
    const double v = img.scaled(static_cast<std::uint16_t>(value));
    const double p = t.negate ? v / 255.0 : (255.0 - v) / 255.0;
    cell_of[value] = p > t.occupied ? Cell::occupied : (p < t.free ? Cell::free : Cell::unknown);
  }
  OccupancyGrid grid(spec, Cell::unknown);
  for (int row = 0; row < img.height; ++row) {
    const int iy = img.height - 1 - row;  // image row 0 is the top: the largest y
    const std::uint16_t* in = &img.values[static_cast<std::size_t>(row) * img.width];
    Cell* out = &grid.at(0, iy);
    for (int ix = 0; ix < img.width; ++ix) out[ix] = cell_of[in[ix]];
  }
  return grid;
}

std::string where(const std::filesystem::path& path, const YAML::Mark& mark) {
  return path.string() + ":" + std::to_string(mark.line + 1) + ":" +
         std::to_string(mark.column + 1);
}

double yaml_number(const std::filesystem::path& path, const YAML::Node& node,
                   const std::string& key) {
  try {
    const double v = node.as<double>();
    if (!std::isfinite(v))
      throw InputError(where(path, node.Mark()) + ": " + key + " = " + node.Scalar() +
                       " must be finite");
    return v;
  } catch (const YAML::Exception&) {
    throw InputError(where(path, node.Mark()) + ": " + key + " = '" +
                     (node.IsScalar() ? node.Scalar() : std::string("(not a scalar)")) +
                     "' is not a number");
  }
}

// A key or a text value must be a plain scalar: `? [a]: 1` or `mode: {x: 1}` is refused here,
// not left to throw from yaml-cpp's conversion.
std::string yaml_text(const std::filesystem::path& path, const YAML::Node& node,
                      const std::string& what) {
  if (!node.IsScalar())
    throw InputError(where(path, node.Mark()) + ": " + what + " must be a plain text value");
  return node.Scalar();
}

}  // namespace

GreyImage read_grey_image(const std::filesystem::path& path) {
  const std::string data = read_file(path, kMaxImageBytes);
  if (data.size() >= 2 && data[0] == 'P' && (data[1] == '5' || data[1] == '2'))
    return read_pgm(path, data);
  if (data.size() >= 8 && static_cast<unsigned char>(data[0]) == 0x89 &&
      data.compare(1, 3, "PNG") == 0)
    return read_png(path, data);
  image_error(path, data.empty() ? "empty file" : "not a PGM (P2/P5) or PNG image");
}

OccupancyGrid load_ros_map(const std::filesystem::path& yaml_path) {
  const std::string text = read_file(yaml_path, 1 << 20);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(where(yaml_path, e.mark) + ": malformed YAML: " + e.msg);
  }
  if (!root.IsMap())
    throw InputError(yaml_path.string() + ": expected a YAML mapping of map_server keys");
  static const std::set<std::string> known = {"image",           "resolution",  "origin", "negate",
                                              "occupied_thresh", "free_thresh", "mode"};
  std::set<std::string> seen;
  for (const auto& kv : root) {
    const std::string key = yaml_text(yaml_path, kv.first, "a key");
    if (!known.count(key))
      throw InputError(where(yaml_path, kv.first.Mark()) + ": unknown key '" + key + "'");
    if (!seen.insert(key).second)
      throw InputError(where(yaml_path, kv.first.Mark()) + ": duplicate key '" + key + "'");
  }
  for (const char* key : {"image", "resolution", "origin"})
    if (!seen.count(key)) throw InputError(yaml_path.string() + ": missing key '" + key + "'");

  GridSpec spec;
  spec.resolution = yaml_number(yaml_path, root["resolution"], "resolution");
  if (!(spec.resolution > 0))
    throw InputError(where(yaml_path, root["resolution"].Mark()) +
                     ": resolution = " + show(spec.resolution) + " must be > 0");
  const YAML::Node origin = root["origin"];
  if (!origin.IsSequence() || origin.size() != 3)
    throw InputError(where(yaml_path, origin.Mark()) + ": origin must be a list [x, y, yaw]");
  spec.origin_x = yaml_number(yaml_path, origin[0], "origin[0]");
  spec.origin_y = yaml_number(yaml_path, origin[1], "origin[1]");
  const double yaw = yaml_number(yaml_path, origin[2], "origin[2]");
  if (yaw != 0.0)
    throw InputError(where(yaml_path, origin[2].Mark()) + ": origin yaw = " + show(yaw) +
                     " is not supported (must be 0)");

  Thresholds t;
  if (root["negate"]) {
    const double n = yaml_number(yaml_path, root["negate"], "negate");
    if (n != 0.0 && n != 1.0)
      throw InputError(where(yaml_path, root["negate"].Mark()) + ": negate = " + show(n) +
                       " must be 0 or 1");
    t.negate = n == 1.0;
  }
  if (root["occupied_thresh"])
    t.occupied = yaml_number(yaml_path, root["occupied_thresh"], "occupied_thresh");
  if (root["free_thresh"]) t.free = yaml_number(yaml_path, root["free_thresh"], "free_thresh");
  if (!(t.occupied >= 0 && t.occupied <= 1))
    throw InputError(yaml_path.string() + ": occupied_thresh = " + show(t.occupied) +
                     " must be in [0, 1]");
  if (!(t.free >= 0 && t.free <= 1))
    throw InputError(yaml_path.string() + ": free_thresh = " + show(t.free) + " must be in [0, 1]");
  if (!(t.free <= t.occupied))
    throw InputError(yaml_path.string() + ": free_thresh = " + show(t.free) +
                     " must be <= occupied_thresh = " + show(t.occupied));
  if (root["mode"]) {
    const std::string mode = yaml_text(yaml_path, root["mode"], "mode");
    if (mode != "trinary")
      throw InputError(where(yaml_path, root["mode"].Mark()) + ": mode = '" + mode +
                       "' is not supported (only trinary)");
  }

  const YAML::Node image_node = root["image"];
  if (!image_node.IsScalar() || image_node.Scalar().empty())
    throw InputError(where(yaml_path, image_node.Mark()) + ": image must be a file name");
  std::filesystem::path image = image_node.Scalar();
  if (image.is_relative()) image = yaml_path.parent_path() / image;
  try {
    return to_grid(read_grey_image(image), spec, t);
  } catch (const InputError& e) {
    throw InputError(where(yaml_path, image_node.Mark()) + ": image: " + e.what());
  }
}

OccupancyGrid load_pgm_map(const std::filesystem::path& image_path, double resolution,
                           double origin_x, double origin_y) {
  require_positive("resolution", resolution);
  require_finite("origin_x", origin_x);
  require_finite("origin_y", origin_y);
  GridSpec spec;
  spec.resolution = resolution;
  spec.origin_x = origin_x;
  spec.origin_y = origin_y;
  return to_grid(read_grey_image(image_path), spec, Thresholds{});
}

void write_ros_map(const OccupancyGrid& grid, const std::filesystem::path& yaml_path) {
  const GridSpec& g = grid.spec;
  std::filesystem::path pgm = yaml_path;
  pgm.replace_extension(".pgm");
  std::string data = "P5\n" + std::to_string(g.nx) + " " + std::to_string(g.ny) + "\n255\n";
  const std::size_t header = data.size();
  data.resize(header + g.cell_count());
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix) {
      const Cell c = grid.at(ix, iy);
      data[header + static_cast<std::size_t>(g.ny - 1 - iy) * g.nx + ix] =
          static_cast<char>(c == Cell::free ? 254 : (c == Cell::occupied ? 0 : 205));
    }
  write_file_atomic(pgm, data);
  write_file_atomic(yaml_path,
                    "image: " + pgm.filename().string() + "\nresolution: " + show(g.resolution) +
                        "\norigin: [" + show(g.origin_x) + ", " + show(g.origin_y) +
                        ", 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
}

}  // namespace tentacles
