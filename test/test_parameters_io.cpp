#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <random>
#include <string>

#include "pcl_greenseg/io/parameters_io.h"
#include "pcl_greenseg/io/pcd_io.h"
#include "temp_folder.h"

namespace fs = std::filesystem;
using pcl_greenseg::GreenSegParameters;
using pcl_greenseg::loadParameters;
using pcl_greenseg::parseParameters;
using pcl_greenseg::toYaml;

namespace {

// Beside the sources, wherever the build directory is.
const std::string kDefaultFile =
    (fs::path(__FILE__).parent_path().parent_path() / "config" / "greenseg_default.yaml").string();

/// Every field differs from its default and is still valid; doubles without short decimals.
GreenSegParameters nonDefault() {
  GreenSegParameters p;
  p.max_surface_height = 0.1 + 0.2;
  p.max_incline = 89.99999999999999;
  p.robot_height = 1.0 / 3.0;
  p.n_neighbors = 17;
  p.r_neighbors = 1e-7;
  p.rho_min = 0.7071067811865476;
  p.kappa_max = 0.3333333333333333;
  p.r_growing = 0.075;
  p.max_distance_filtered = 12345.678;
  p.min_distance_filtered = 0.0;
  p.radial_min_distance = 5e-324;  // the smallest subnormal still round-trips
  p.distance_reference = pcl_greenseg::DistanceReference::kRange;
  p.plane_method = pcl_greenseg::PlaneMethod::kGpf;
  p.height_reference = pcl_greenseg::HeightReference::kBaseLink;
  p.ransac_iterations = 2147483647;
  p.ransac_seed = 0xffffffffU;
  p.plane_refinement_iterations = 1;
  p.gpf_lpr_fraction = 1.0;
  p.gpf_seed_threshold = 0.0123;
  p.plane_max_samples = 3;
  p.seed_rule = pcl_greenseg::SeedRule::kClosest;
  p.seed_band = 2.5;
  p.max_step = 0.1 / 3.0;
  p.kappa_noise = 0.2;
  p.halo_tolerance = 0.007;
  p.halo_clearance = 0.0125;
  p.component_band = 0.03;
  p.min_component_points = 7;
  p.gap_height = 0.015;
  p.component_depth = 0.045;
  return p;
}

/// toYaml writes every field in shortest round-trip form: equal text is equal values.
void expectSameParameters(const GreenSegParameters& a, const GreenSegParameters& b) {
  EXPECT_EQ(toYaml(a), toYaml(b));
}

/// Parsing `yaml` fails with exactly `expected` and leaves the parameters alone.
void expectParseError(const std::string& yaml, const std::string& expected) {
  GreenSegParameters p = nonDefault();
  std::string error;
  EXPECT_FALSE(parseParameters(yaml, p, error)) << yaml;
  EXPECT_EQ(error, expected) << yaml;
  expectSameParameters(p, nonDefault());
}

TEST(ParametersIo, RoundTripsNonDefaultValuesExactly) {
  const GreenSegParameters original = nonDefault();
  ASSERT_EQ(pcl_greenseg::validate(original), "");
  GreenSegParameters parsed;
  std::string error;
  ASSERT_TRUE(parseParameters(toYaml(original), parsed, error)) << error;
  expectSameParameters(parsed, original);
  EXPECT_EQ(parsed.max_surface_height, 0.1 + 0.2);
  EXPECT_EQ(parsed.robot_height, 1.0 / 3.0);
  EXPECT_EQ(parsed.radial_min_distance, 5e-324);
  EXPECT_EQ(parsed.ransac_seed, 0xffffffffU);
  EXPECT_EQ(parsed.ransac_iterations, 2147483647);
  EXPECT_EQ(parsed.plane_method, pcl_greenseg::PlaneMethod::kGpf);
  EXPECT_EQ(parsed.seed_rule, pcl_greenseg::SeedRule::kClosest);
}

TEST(ParametersIo, ToYamlWritesEveryKeyWithAComment) {
  const std::string yaml = toYaml(GreenSegParameters());
  for (const char* line : {"max_surface_height: 0.12", "n_neighbors: 30", "ransac_seed: 0x9e3779b9",
                           "max_incline: 30.0", "plane_method: ransac", "seed_rule: band",
                           "distance_reference: camera_depth", "height_reference: plane",
                           "kappa_noise: 0.25", "max_step: 0.0"}) {
    const std::size_t at = yaml.find(std::string("\n") + line + " ");
    ASSERT_NE(at, std::string::npos) << line << "\n" << yaml;
    EXPECT_NE(yaml.substr(at + 1, yaml.find('\n', at + 1) - at - 1).find("  # "), std::string::npos)
        << line;
  }
}

TEST(ParametersIo, MissingKeysKeepTheirValues) {
  GreenSegParameters p;
  p.robot_height = 0.7;
  std::string error;
  ASSERT_TRUE(parseParameters("rho_min: 0.8\nplane_method: 'gpf'\nransac_seed: 42\n", p, error))
      << error;
  EXPECT_EQ(p.rho_min, 0.8);
  EXPECT_EQ(p.plane_method, pcl_greenseg::PlaneMethod::kGpf);
  EXPECT_EQ(p.ransac_seed, 42U);
  EXPECT_EQ(p.robot_height, 0.7);
  EXPECT_EQ(p.n_neighbors, 30);
}

TEST(ParametersIo, EmptyDocumentsChangeNothing) {
  for (const char* yaml : {"", "\n", "# only a comment\n", "~\n", "{}"}) {
    GreenSegParameters p = nonDefault();
    std::string error;
    EXPECT_TRUE(parseParameters(yaml, p, error)) << yaml << ": " << error;
    expectSameParameters(p, nonDefault());
  }
}

TEST(ParametersIo, RejectsUnknownKeys) {
  expectParseError("max_surface_height: 0.1\nrobot_height: 0.6\nfoo: 1\n",
                   "unknown parameter 'foo' (line 3)");
  expectParseError("rho_min: 0.9\nrho_min: 0.8\n",
                   "'rho_min' (line 2): repeated (first on line 1)");
}

TEST(ParametersIo, RejectsWrongTypes) {
  expectParseError("n_neighbors: 1.5\n",
                   "'n_neighbors' (line 1): expected an integer in [-2147483648, 2147483647], got "
                   "'1.5'");
  expectParseError("\nn_neighbors: 1e3\n",
                   "'n_neighbors' (line 2): expected an integer in [-2147483648, 2147483647], got "
                   "'1e3'");
  expectParseError("ransac_iterations: 99999999999\n",
                   "'ransac_iterations' (line 1): expected an integer in [-2147483648, "
                   "2147483647], got '99999999999'");
  expectParseError("ransac_seed: -1\n",
                   "'ransac_seed' (line 1): expected an integer in [0, 4294967295], got '-1'");
  expectParseError("rho_min: abc\n", "'rho_min' (line 1): expected a finite number, got 'abc'");
  expectParseError("rho_min: '0.5'\n",
                   "'rho_min' (line 1): expected a number, got the string '0.5'");
  expectParseError("rho_min: [0.5]\n", "'rho_min' (line 1): expected a number, got a list");
  expectParseError("rho_min:\n", "'rho_min' (line 1): expected a number, got nothing");
  expectParseError("rho_min: .inf\n", "'rho_min' (line 1): expected a finite number, got '.inf'");
  expectParseError("n_neighbors: true\n",
                   "'n_neighbors' (line 1): expected an integer in [-2147483648, 2147483647], got "
                   "'true'");
  expectParseError("plane_method: RANSAC\n",
                   "'plane_method' (line 1): expected one of ransac | gpf, got 'RANSAC'");
  expectParseError("seed_rule: {a: 1}\n",
                   "'seed_rule' (line 1): expected a value or a list, got "
                   "a mapping");
}

TEST(ParametersIo, RejectsValuesThatFailValidation) {
  expectParseError("rho_min: 1.5\n", "parameter rho_min = 1.5 must be in (0, 1]");
  expectParseError("robot_height: 0.1\n",
                   "parameter robot_height = 0.1 must be > max_surface_height");
  expectParseError("max_step: -0.01\n", "parameter max_step = -0.01 must be >= 0 (0 = no limit)");
}

TEST(ParametersIo, ValidateRejectsNegativeAndNonFiniteMaxStep) {
  GreenSegParameters p;
  EXPECT_EQ(pcl_greenseg::validate(p), "");  // 0: no limit, the paper's reading
  p.max_step = 0.02;
  EXPECT_EQ(pcl_greenseg::validate(p), "");
  for (const double bad : {-1e-9, -0.02, std::nan(""), std::numeric_limits<double>::infinity()}) {
    p.max_step = bad;
    EXPECT_NE(pcl_greenseg::validate(p).find("parameter max_step = "), std::string::npos) << bad;
  }
}

/// validate() accepts each of `good` in the integer field and names the field for each of
/// `bad`; the field's default is `by_default`.
void expectIntegerRange(int GreenSegParameters::*field, const std::string& name, int by_default,
                        std::initializer_list<int> good, std::initializer_list<int> bad) {
  GreenSegParameters p;
  EXPECT_EQ(p.*field, by_default) << name;
  for (const int value : good) {
    p.*field = value;
    EXPECT_EQ(pcl_greenseg::validate(p), "") << name << ' ' << value;
  }
  for (const int value : bad) {
    p.*field = value;
    EXPECT_NE(pcl_greenseg::validate(p).find("parameter " + name + " = "), std::string::npos)
        << name << ' ' << value;
  }
}

TEST(ParametersIo, FrameThreadsAreZeroToTwoHundredFiftySix) {
  // Single-threaded unless asked.
  expectIntegerRange(&GreenSegParameters::frame_threads, "frame_threads", 1, {0, 1, 2, 256},
                     {-1, 257});
}

TEST(ParametersIo, TheBoxBoundaryIsZeroToEightPixels) {
  expectIntegerRange(&GreenSegParameters::box_boundary, "box_boundary", 1, {0, 1, 8}, {-1, 9});
}

TEST(ParametersIo, TheBoxPassesAreOneToSixtyFour) {
  expectIntegerRange(&GreenSegParameters::box_passes, "box_passes", 8, {1, 4, 64}, {0, 65});
}

TEST(ParametersIo, TheBoxRejectPassesAreOneToSixtyFour) {
  expectIntegerRange(&GreenSegParameters::box_reject_passes, "box_reject_passes", 8, {1, 2, 64},
                     {0, 65});
}

TEST(ParametersIo, TheDecimationIsOneToFour) {
  expectIntegerRange(&GreenSegParameters::decimation, "decimation", 1, {1, 2, 4}, {0, 5});
  expectIntegerRange(&GreenSegParameters::decimation_rows, "decimation_rows", 4, {0, 4, 64},
                     {-1, 65});
  expectIntegerRange(&GreenSegParameters::decimation_boundary, "decimation_boundary", 0, {0, 1, 2},
                     {-1, 3});
}

TEST(ParametersIo, RejectsSyntaxErrorsAndNonMappings) {
  expectParseError("rho_min: [0.5\nkappa_max: 0.1\n", "line 2: end of sequence flow not found");
  expectParseError("- rho_min\n- 0.5\n",
                   "line 1: expected a mapping of keys to values, got a list");
  expectParseError("just words\n",
                   "line 1: expected a mapping of keys to values, got a single value");
  expectParseError("rho_min: 0.5\n---\nrho_min: 0.6\n", "more than one YAML document");
}

class ParametersIoFiles : public pcl_greenseg::test::TempFolderTest {
 protected:
  using pcl_greenseg::test::TempFolderTest::writeFile;
  std::string writeFile(const std::string& text) const { return writeFile("params.yaml", text); }
};

TEST_F(ParametersIoFiles, ErrorsNameTheFile) {
  GreenSegParameters p;
  std::string error;
  std::string path = writeFile("max_surface_height: 0.1\nrobot_height: 0.6\nfoo: 1\n");
  EXPECT_FALSE(loadParameters(path, p, error));
  EXPECT_EQ(error, path + ": unknown parameter 'foo' (line 3)");
  EXPECT_FALSE(loadParameters(writeFile("rho_min: 1.5\n"), p, error));
  EXPECT_EQ(error, path + ": parameter rho_min = 1.5 must be in (0, 1]");
  EXPECT_FALSE(loadParameters((dir_ / "missing.yaml").string(), p, error));
  EXPECT_EQ(error, (dir_ / "missing.yaml").string() + ": No such file or directory");
  expectSameParameters(p, GreenSegParameters());

  ASSERT_TRUE(loadParameters(writeFile(""), p, error)) << error;
  expectSameParameters(p, GreenSegParameters());
}

TEST_F(ParametersIoFiles, ShippedDefaultFileHoldsTheDefaults) {
  // Start away from the defaults so that every key must come from the file.
  GreenSegParameters p = nonDefault();
  std::string error;
  ASSERT_TRUE(loadParameters(kDefaultFile, p, error)) << error;
  expectSameParameters(p, GreenSegParameters());

  std::string text;
  ASSERT_TRUE(pcl_greenseg::readTextFile(kDefaultFile, text, error)) << error;
  EXPECT_EQ(text, toYaml(GreenSegParameters()))
      << "regenerate config/greenseg_default.yaml from toYaml()";
}

TEST(ParametersIo, NumbersParseStrictlyAndFormatShortest) {
  using pcl_greenseg::formatNumber;
  using pcl_greenseg::parseNumber;
  EXPECT_EQ(formatNumber(0.1), "0.1");
  EXPECT_EQ(formatNumber(30.0), "30.0");
  EXPECT_EQ(formatNumber(-2.5e-8), "-2.5e-08");
  double v = 0.0;
  EXPECT_TRUE(parseNumber("+2", v));
  EXPECT_EQ(v, 2.0);
  EXPECT_TRUE(parseNumber("-0.25", v));
  EXPECT_EQ(v, -0.25);
  for (const char* bad : {"", "1,5", "1.5abc", " 1", "+-1", "--1", "inf", "nan", "1e999", "0x10"})
    EXPECT_FALSE(parseNumber(bad, v)) << bad;

  std::mt19937_64 random(7);
  for (int i = 0; i < 10000; ++i) {
    const std::uint64_t bits = random();
    double value = 0.0;
    std::memcpy(&value, &bits, sizeof(value));
    if (!std::isfinite(value)) continue;
    double back = 0.0;
    ASSERT_TRUE(parseNumber(formatNumber(value), back)) << formatNumber(value);
    ASSERT_EQ(std::memcmp(&back, &value, sizeof(value)), 0) << formatNumber(value);
  }
}

}  // namespace
