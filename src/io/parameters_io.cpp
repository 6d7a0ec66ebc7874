#include "pcl_greenseg/io/parameters_io.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <sstream>
#include <variant>

#include "pcl_greenseg/io/pcd_io.h"
#include "yaml_document.h"

namespace pcl_greenseg {

namespace {

/// Only where each document starts: enough to count documents without building them.
class DocumentStarts : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> marks;
  void OnDocumentStart(const YAML::Mark& mark) override { marks.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

std::string yamlError(const YAML::Exception& e) {
  if (e.mark.is_null()) return e.msg;
  return "line " + std::to_string(e.mark.line + 1) + ": " + e.msg;
}

/// One plain (unquoted) scalar, as every numeric parameter must be.
bool singlePlainScalar(const YamlEntry& entry, const char* expected, std::string& error) {
  if (entry.values.empty()) {
    error = entry.where() + ": expected " + expected + ", got nothing";
  } else if (entry.sequence) {
    error = entry.where() + ": expected " + expected + ", got a list";
  } else if (entry.quoted) {
    error = entry.where() + ": expected " + expected + ", got the string '" +
            printable(entry.values.front()) + "'";
  } else {
    return true;
  }
  return false;
}

/// Decimal ("-12") or hexadecimal ("0x9e3779b9"), nothing else: "1.5" and "1e3" are not
/// integers, and yaml-cpp's own conversion would accept octal and trailing junk.
bool yamlInteger(const YamlEntry& entry, long long min, long long max, long long& out,
                 std::string& error) {
  if (!singlePlainScalar(entry, "an integer", error)) return false;
  const std::string& text = entry.values.front();
  const char* first = text.data();
  const char* last = first + text.size();
  int base = 10;
  if (text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X')) {
    first += 2;
    base = 16;
  } else if (first != last && *first == '+') {
    ++first;
  }
  const bool digits_follow = first != last && *first != '-' && *first != '+';
  long long value = 0;
  const auto [end, ec] = std::from_chars(first, last, value, base);
  if (!digits_follow || ec != std::errc() || end != last || value < min || value > max) {
    error = entry.where() + ": expected an integer in [" + std::to_string(min) + ", " +
            std::to_string(max) + "], got '" + printable(text) + "'";
    return false;
  }
  out = value;
  return true;
}

using P = GreenSegParameters;
using Member =
    std::variant<double P::*, int P::*, std::uint32_t P::*, PlaneMethod P::*, HeightReference P::*,
                 DistanceReference P::*, SeedRule P::*, SearchMethod P::*>;

/// Every parameter once: the parser, the writer and the shipped default file all follow it.
struct Field {
  const char* name;
  Member member;
  const char* comment;
  const char* choices = nullptr;  ///< enums only
  const char* section = nullptr;  ///< starts a new group in toYaml
};

const Field kFields[] = {
    {"max_surface_height", &P::max_surface_height, "h_ground [m]: plane tolerance (Eqs. 6, 18)",
     nullptr, "Table 2 of the paper"},
    {"max_incline", &P::max_incline, "theta_max [deg]: horizontal prior (Eqs. 4, 6)"},
    {"robot_height", &P::robot_height, "H_robot [m]: obstacle / above boundary (Eq. 6)"},
    {"n_neighbors", &P::n_neighbors, "minimum |N_i| for a local normal (Sec. 3.2.1)"},
    {"r_neighbors", &P::r_neighbors, "r [m]: neighbourhood radius (Eq. 10)"},
    {"rho_min", &P::rho_min, "rho_min: normal consistency threshold (Eq. 14)"},
    {"kappa_max", &P::kappa_max, "kappa_max: curvature threshold (Eq. 16)"},
    {"r_growing", &P::r_growing, "r_g [m]: region-growing adjacency (Eq. 18)"},
    {"max_distance_filtered", &P::max_distance_filtered,
     "[m] farthest distance kept (see distance_reference)"},
    {"min_distance_filtered", &P::min_distance_filtered,
     "[m] nearest distance kept (see distance_reference)"},
    {"radial_min_distance", &P::radial_min_distance, "d_min [m] on sqrt(x^2 + y^2) in base_link",
     nullptr, "Eq. 2"},
    {"distance_reference", &P::distance_reference, "distance measured by min/max_distance_filtered",
     "camera_depth | range", "implementation choices"},
    {"plane_method", &P::plane_method, "how the global ground plane is found", "ransac | gpf"},
    {"height_reference", &P::height_reference, "Eq. 6's z: distance to the plane, or base_link z",
     "plane | base_link"},
    {"ransac_iterations", &P::ransac_iterations, "RANSAC hypotheses at most"},
    {"ransac_confidence", &P::ransac_confidence,
     "stop once an all-ground sample is this likely (1 = every hypothesis)"},
    {"ransac_seed", &P::ransac_seed, "fixed RANSAC seed: same input, same labels"},
    {"plane_refinement_iterations", &P::plane_refinement_iterations,
     "most Eq. 7 refits while the inlier set still changes"},
    {"gpf_iterations", &P::gpf_iterations, "GPF: refits of the seed plane on its inliers"},
    {"gpf_lpr_fraction", &P::gpf_lpr_fraction, "GPF: share of lowest points averaged as the LPR"},
    {"gpf_seed_threshold", &P::gpf_seed_threshold, "GPF [m]: seeds lie below LPR height + this"},
    {"plane_max_samples", &P::plane_max_samples,
     "points used for the initial plane fit (fixed stride)"},
    {"seed_rule", &P::seed_rule, "region-growing seed (Eq. 17)", "closest | band"},
    {"seed_band", &P::seed_band, "[m] width of the xy band for seed_rule band"},
    {"max_step", &P::max_step, "[m] largest |delta_i - delta_j| of one Eq. 18 link; 0 = no limit"},
    {"kappa_noise", &P::kappa_noise, "rejected ground above this kappa becomes noise"},
    {"halo_tolerance", &P::halo_tolerance,
     "[m] rejected ground re-estimated from its own surface (|delta_j - delta_i| <= this); 0 = "
     "off"},
    {"halo_clearance", &P::halo_clearance,
     "[m] ... unless another surface lies this close along the plane"},
    {"component_band", &P::component_band,
     "[m] accept every Eq. 18 component whose mean delta is this close to the lowest large one's; "
     "0 = the "
     "seed's only"},
    {"component_depth", &P::component_depth,
     "[m] ... and every one whose mean delta lies up to this far below it; 0 = the band on both "
     "sides"},
    {"gap_height", &P::gap_height,
     "[m] organized: no Eq. 18 link across a gap that holds a point this far above both ends; 0 = "
     "off"},
    {"raised_rho_min", &P::raised_rho_min,
     "a point more than raised_height above the plane, kappa above raised_kappa, needs rho >= "
     "this (Eq. 14); 0 = off"},
    {"raised_height", &P::raised_height, "[m] ... where raised_rho_min starts to hold"},
    {"raised_kappa", &P::raised_kappa, "... for points whose kappa exceeds this"},
    {"min_component_points", &P::min_component_points,
     "smallest component accepted under component_band"},
    {"min_component_area", &P::min_component_area,
     "[m^2] organized: size components by the floor they cover, not their points; 0 = points"},
    {"density_fill", &P::density_fill,
     "organized: |N_i| needs min(n_neighbors, this share of the samples a sphere of r holds at "
     "p_i's depth and angle); 0 = n_neighbors everywhere"},
    {"search", &P::search,
     "neighbours for Eqs. 10-19: image grid (organized, exact), its lattice or depth-gated boxes "
     "(real "
     "time), kd-tree "
     "(the reference) or 1 cm voxels (fast, any cloud)",
     "auto | organized | kdtree | lattice | box | voxel"},
    {"box_boundary", &P::box_boundary,
     "[pixels] search = box: points this near a label change take a finer sphere (boxed: sampled, "
     "sampled: exact); 0 = off"},
    {"box_passes", &P::box_passes,
     "search = box: rounds of the box_boundary pass (each takes the neighbours of the points "
     "the last one turned); 8 = closest to the exact labels, 4 = same missed obstacles, higher "
     "mean IoU"},
    {"box_reject_passes", &P::box_reject_passes,
     "search = box: of those rounds, how many also put in question the ground beside a point "
     "a sphere rejected (later ones only the rejected points beside new ground); 2 in "
     "-realtime"},
    {"decimation", &P::decimation,
     "[pixels] organized clouds: Eqs. 3-21 on every S-th pixel (1, 2 and 6 on all), labels "
     "carried to the rest by the nearest sample; 1 = every pixel"},
    {"decimation_rows", &P::decimation_rows,
     "[lattice rows] decimation > 1: rejected base ground whose disk spans fewer lattice rows "
     "takes its sphere on every pixel (the far floor); 0 = off"},
    {"decimation_boundary", &P::decimation_boundary,
     "decimation > 1: 1 = a pixel beside a sample that is not ground decides on its own "
     "sphere (thin stems; fewer missed obstacles, slower); 2 = also the ground pixels beside "
     "rejected ground (one ring, fewer still); 0 = off"},
    {"frame_threads", &P::frame_threads,
     "threads for the organized neighbourhoods of one frame (0 = all; same labels)"},
};

struct ValueReader {
  const YamlEntry& entry;
  const Field& field;
  P& parameters;
  std::string& error;

  bool operator()(double P::*member) const {
    std::vector<double> value;
    if (!yamlNumbers(entry, 0, value, error)) return false;
    parameters.*member = value.front();
    return true;
  }
  bool operator()(int P::*member) const {
    long long value = 0;
    if (!yamlInteger(entry, std::numeric_limits<int>::min(), std::numeric_limits<int>::max(), value,
                     error))
      return false;
    parameters.*member = static_cast<int>(value);
    return true;
  }
  bool operator()(std::uint32_t P::*member) const {
    long long value = 0;
    if (!yamlInteger(entry, 0, std::numeric_limits<std::uint32_t>::max(), value, error))
      return false;
    parameters.*member = static_cast<std::uint32_t>(value);
    return true;
  }
  template <typename Enum>
  bool operator()(Enum P::*member) const {
    // Quotes are fine here: an enum value is a string either way.
    if (entry.values.size() == 1 && !entry.sequence &&
        fromString(entry.values.front(), parameters.*member))
      return true;
    error = entry.where() + ": expected one of " + field.choices + ", got " +
            (entry.values.empty() ? std::string("nothing")
             : entry.sequence     ? std::string("a list")
                                  : "'" + printable(entry.values.front()) + "'");
    return false;
  }
};

struct ValueWriter {
  const P& parameters;

  std::string operator()(double P::*member) const { return formatNumber(parameters.*member); }
  std::string operator()(int P::*member) const { return std::to_string(parameters.*member); }
  std::string operator()(std::uint32_t P::*member) const {
    // Seeds read best in hex, as they are written in the source.
    char buffer[16];
    const auto result = std::to_chars(buffer, buffer + sizeof(buffer), parameters.*member, 16);
    return "0x" + std::string(buffer, result.ptr);
  }
  template <typename Enum>
  std::string operator()(Enum P::*member) const {
    return toString(parameters.*member);
  }
};

}  // namespace

std::string printable(const std::string& text) {
  constexpr std::size_t kMaxLength = 40;
  std::string out;
  for (char c : text.substr(0, kMaxLength))
    out += (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) ? '?' : c;
  if (text.size() > kMaxLength) out += "...";
  return out;
}

bool parseNumber(const std::string& text, double& out) {
  const char* first = text.data();
  const char* last = first + text.size();
  if (first != last && *first == '+') ++first;
  // "+-1" must not pass as -1.
  if (first == last || *first == '+' || (*first == '-' && first != text.data())) return false;
  double value = 0.0;
  const auto [end, ec] = std::from_chars(first, last, value);
  if (ec != std::errc() || end != last || !std::isfinite(value)) return false;
  out = value;
  return true;
}

std::string formatNumber(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  std::string text(buffer, result.ptr);
  // "30" would read back fine, but "30.0" says the parameter is not an integer.
  if (std::isfinite(value) && text.find_first_of(".e") == std::string::npos) text += ".0";
  return text;
}

std::string YamlEntry::where() const {
  return "'" + printable(key) + "' (line " + std::to_string(line) + ")";
}

namespace detail {

bool loadYamlDocument(const std::string& text, YAML::Node& root, std::string& error) {
  std::istringstream stream(text);
  YAML::Parser parser(stream);
  DocumentStarts starts;
  // Three documents at most: a repeated call is what never returns on a stray ','.
  for (int documents = 0; documents < 3 && parser.HandleNextDocument(starts); ++documents) {
  }
  for (std::size_t i = 1; i < starts.marks.size(); ++i) {
    const YAML::Mark& mark = starts.marks[i];
    if (mark.pos != starts.marks[i - 1].pos) continue;
    // A document that consumed nothing: its first token cannot start a YAML node.
    const std::size_t at = static_cast<std::size_t>(mark.pos);
    error = "line " + std::to_string(mark.line + 1) + ", column " +
            std::to_string(mark.column + 1) + ": unexpected '" +
            printable(at < text.size() ? text.substr(at, 1) : std::string()) +
            "' (outside [] or {})";
    return false;
  }
  if (starts.marks.size() > 1) {
    error = "more than one YAML document";
    return false;
  }
  root = YAML::Load(text);
  return true;
}

}  // namespace detail

bool parseFlatYaml(const std::string& yaml, std::vector<YamlEntry>& entries, std::string& error) {
  try {
    YAML::Node document;
    if (!detail::loadYamlDocument(yaml, document, error)) return false;
    const YAML::Node& root = document;
    std::vector<YamlEntry> result;
    if (root.IsNull()) {
      entries = std::move(result);
      return true;
    }
    if (!root.IsMap()) {
      error = "line " + std::to_string(root.Mark().line + 1) + ": expected a mapping of keys to " +
              "values, got a " + (root.IsSequence() ? "list" : "single value");
      return false;
    }
    for (const auto& item : root) {
      YamlEntry entry;
      entry.line = item.first.Mark().line + 1;
      if (!item.first.IsScalar()) {
        error = "line " + std::to_string(entry.line) + ": keys must be plain names";
        return false;
      }
      entry.key = item.first.Scalar();
      for (const YamlEntry& earlier : result) {
        if (earlier.key == entry.key) {
          error = entry.where() + ": repeated (first on line " + std::to_string(earlier.line) + ")";
          return false;
        }
      }
      const YAML::Node& value = item.second;
      entry.sequence = value.IsSequence();
      if (value.IsMap()) {
        error = entry.where() + ": expected a value or a list, got a mapping";
        return false;
      }
      const auto take = [&entry](const YAML::Node& scalar) {
        entry.values.push_back(scalar.Scalar());
        // yaml-cpp tags plain scalars "?", quoted ones "!" and explicit tags by name.
        if (scalar.Tag() != "?") entry.quoted = true;
      };
      if (value.IsScalar()) take(value);
      for (std::size_t i = 0; entry.sequence && i < value.size(); ++i) {
        if (!value[i].IsScalar()) {
          error = entry.where() + ": list item " + std::to_string(i + 1) + " is not a value";
          return false;
        }
        take(value[i]);
      }
      result.push_back(std::move(entry));
    }
    entries = std::move(result);
    return true;
  } catch (const YAML::Exception& e) {
    error = yamlError(e);
  } catch (const std::exception& e) {
    error = std::string("cannot parse YAML: ") + e.what();
  }
  return false;
}

bool yamlNumbers(const YamlEntry& entry, std::size_t count, std::vector<double>& out,
                 std::string& error) {
  if (count == 0) {
    if (!singlePlainScalar(entry, "a number", error)) return false;
  } else if (!entry.sequence || entry.values.size() != count) {
    error = entry.where() + ": expected a list of " + std::to_string(count) + " numbers, got " +
            (entry.sequence ? std::to_string(entry.values.size()) : std::string("a single value"));
    return false;
  }
  std::vector<double> values(entry.values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (entry.quoted || !parseNumber(entry.values[i], values[i])) {
      error =
          entry.where() + ": expected a finite number, got '" + printable(entry.values[i]) + "'";
      return false;
    }
  }
  out = std::move(values);
  return true;
}

bool parseParameters(const std::string& yaml, GreenSegParameters& parameters, std::string& error) {
  try {
    std::vector<YamlEntry> entries;
    if (!parseFlatYaml(yaml, entries, error)) return false;
    // Work on a copy: a file that fails halfway must not leave half its values applied.
    GreenSegParameters result = parameters;
    for (const YamlEntry& entry : entries) {
      const Field* field = nullptr;
      for (const Field& candidate : kFields)
        if (entry.key == candidate.name) field = &candidate;
      if (field == nullptr) {
        error = "unknown parameter " + entry.where();
        return false;
      }
      if (!std::visit(ValueReader{entry, *field, result, error}, field->member)) return false;
    }
    const std::string invalid = validate(result);
    if (!invalid.empty()) {
      error = invalid;
      return false;
    }
    parameters = result;
    return true;
  } catch (const std::exception& e) {
    error = std::string("cannot read parameters: ") + e.what();
    return false;
  }
}

bool loadParameters(const std::string& path, GreenSegParameters& parameters, std::string& error) {
  std::string text;
  if (!readTextFile(path, text, error)) return false;
  if (parseParameters(text, parameters, error)) return true;
  error = path + ": " + error;
  return false;
}

std::string toYaml(const GreenSegParameters& parameters) {
  constexpr std::size_t kCommentColumn = 36;
  std::string out =
      "# GreenSeg ground segmentation parameters (pcl_greenseg). Keys are the\n"
      "# GreenSegParameters field names; a file may set any subset of them, and keys it\n"
      "# leaves out keep their defaults.\n";
  for (const Field& field : kFields) {
    if (field.section != nullptr) out += std::string("\n# ---- ") + field.section + " ----\n";
    std::string line =
        std::string(field.name) + ": " + std::visit(ValueWriter{parameters}, field.member);
    line.resize(std::max(line.size() + 2, kCommentColumn), ' ');
    line += "# ";
    if (field.choices != nullptr) line += std::string(field.choices) + ": ";
    line += field.comment;
    out += line + "\n";
  }
  return out;
}

}  // namespace pcl_greenseg
