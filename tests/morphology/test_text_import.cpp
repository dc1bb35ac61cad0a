// The plain-text aggregate list (docs/morphology.md, "Text aggregate list"): parsing, unit
// conversion, bond lines versus the distance criterion, and errors naming file and line.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "morphology/geometries.hpp"
#include "morphology/text_import.hpp"

namespace sm = shearagg::morphology;
using shearagg::ErrorKind;
using shearagg::Vec3;

namespace {

struct Failure {
  ErrorKind kind = ErrorKind::Internal;  // Internal: no error raised
  std::string msg;
};

Failure parse_fail(const std::string& text, sm::TextImportOptions o = {}) {
  try {
    sm::parse_aggregate_text(text, "in.txt", o);
  } catch (const shearagg::Error& e) {
    return {e.kind(), e.what()};
  }
  return {};
}

}  // namespace

TEST(MorphologyText, ParsesIdsCoordinatesCommentsAndSeparators) {
  const std::string text =
      "# header comment\n"
      "\n"
      "7 0 0 0   # trailing comment\n"
      "3,0,0,0\r\n"
      "7\t2.0\t0\t0\n"
      "3, 2, 0, 0\n"
      "3 4e0 0 0\n";
  const auto t = sm::parse_aggregate_text(text, "in.txt", {});
  ASSERT_EQ(t.aggregates.size(), 2u);
  EXPECT_EQ(t.aggregates[0].id, 3);  // sorted by id
  EXPECT_EQ(t.aggregates[1].id, 7);
  EXPECT_EQ(t.aggregates[0].size(), 3);
  EXPECT_EQ(t.aggregates[1].size(), 2);
  EXPECT_EQ(t.aggregates[0].x[2], Vec3(4, 0, 0));
  EXPECT_EQ(t.units, sm::LengthUnit::A);
  EXPECT_FALSE(t.radius_m.has_value());
  EXPECT_FALSE(t.bonds_from_file);
  // Distance criterion: chain 3 has bonds (0,1), (1,2); the 4a pair (0,2) is not bonded.
  ASSERT_EQ(t.aggregates[0].bonds.size(), 2u);
  EXPECT_EQ(t.aggregates[0].bonds[0].p, 0);
  EXPECT_EQ(t.aggregates[0].bonds[0].q, 1);
  EXPECT_EQ(t.aggregates[0].bonds[1].p, 1);
  EXPECT_EQ(t.aggregates[0].bonds[1].q, 2);
}

// Metres: x / a. 1e-6 m with a = 5e-7 m is exactly 2 a (both values are exact in binary up
// to one rounding of the division: compare to 1e-15).
TEST(MorphologyText, MetresAreConvertedWithTheRadius) {
  const auto t = sm::parse_aggregate_text("units m\nradius 5e-7\n1 0 0 0\n1 1e-6 0 0\n", "in.txt", {});
  EXPECT_EQ(t.units, sm::LengthUnit::Metre);
  ASSERT_TRUE(t.radius_m);
  EXPECT_EQ(*t.radius_m, 5e-7);
  EXPECT_NEAR(t.aggregates[0].x[1].x(), 2.0, 1e-15);
  EXPECT_EQ(t.aggregates[0].bonds.size(), 1u);
  // The same through options instead of directives.
  sm::TextImportOptions o;
  o.units = sm::LengthUnit::Metre;
  o.radius_m = 5e-7;
  const auto u = sm::parse_aggregate_text("1 0 0 0\n1 1e-6 0 0\n", "in.txt", o);
  EXPECT_NEAR(u.aggregates[0].x[1].x(), 2.0, 1e-15);
}

// Bond lines replace the distance criterion for the whole file.
TEST(MorphologyText, BondLinesAreUsedVerbatim) {
  const auto t = sm::parse_aggregate_text("1 0 0 0\n1 2 0 0\n1 4 0 0\nbond 1 2 1\n", "in.txt", {});
  EXPECT_TRUE(t.bonds_from_file);
  ASSERT_EQ(t.aggregates[0].bonds.size(), 1u);
  EXPECT_EQ(t.aggregates[0].bonds[0].p, 1);
  EXPECT_EQ(t.aggregates[0].bonds[0].q, 2);
}

// Writer and reader agree exactly (shortest round-trip numbers).
TEST(MorphologyText, RoundTrip) {
  std::vector<shearagg::Aggregate> aggs = {sm::testgeo::random_tree(25, 5, 2), sm::testgeo::triangle()};
  const auto back = sm::parse_aggregate_text(sm::format_aggregate_text(aggs, 5e-7), "rt.txt", {});
  ASSERT_EQ(back.aggregates.size(), 2u);
  EXPECT_EQ(*back.radius_m, 5e-7);
  for (const auto& a : back.aggregates) {
    const auto& ref = a.id == 2 ? aggs[0] : aggs[1];
    ASSERT_EQ(a.x.size(), ref.x.size());
    for (std::size_t k = 0; k < a.x.size(); ++k) EXPECT_EQ(a.x[k], ref.x[k]);
    ASSERT_EQ(a.bonds.size(), ref.bonds.size());
    for (std::size_t k = 0; k < a.bonds.size(); ++k) {
      EXPECT_EQ(a.bonds[k].p, ref.bonds[k].p);
      EXPECT_EQ(a.bonds[k].q, ref.bonds[k].q);
    }
  }
}

TEST(MorphologyText, MalformedInputNamesFileAndLine) {
  struct Case {
    std::string text, where, what;
    ErrorKind kind = ErrorKind::Input;
  };
  const std::vector<Case> cases = {
      {"", "in.txt", "no particle lines"},
      {"# only a comment\n\n", "in.txt", "no particle lines"},
      {"1 0 0 0\n1 2 0\n", "in.txt:2:", "found 3 fields"},
      {"1 0 0 0\n1 2 0 0 0\n", "in.txt:2:", "found 5 fields"},
      {"1 0 0 0\nx 2 0 0\n", "in.txt:2:", "not an integer"},
      {"1 0 0 0\n1.5 2 0 0\n", "in.txt:2:", "not an integer"},
      {"1 0 0 0\n1 2 abc 0\n", "in.txt:2:", "not a number"},
      {"1 0 0 0\n1 2 0 nan\n", "in.txt:2:", "non-finite"},
      {"1 0 0 0\n1 inf 0 0\n", "in.txt:2:", "non-finite"},
      {"1 0 0 0\n1 1.5 0 0\n", "lines 1 and 2", "overlap"},
      {"1 0 0 0\nunits a\n", "in.txt:2:", "after the first particle"},
      {"units cm\n1 0 0 0\n", "in.txt:1:", "units a"},
      {"radius -1\n1 0 0 0\n", "in.txt:1:", "radius"},
      {"units m\n1 0 0 0\n", "in.txt", "need the primary radius"},
      {"1 0 0 0\nbond 2 0 1\n", "in.txt:2:", "aggregate 2"},
      {"1 0 0 0\n1 2 0 0\nbond 1 0 2\n", "in.txt:3:", "indices"},
      {"1 0 0 0\nbond 1 0\n", "in.txt:2:", "bond <aggregate_id>"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.text);
    const Failure f = parse_fail(c.text);
    EXPECT_EQ(f.kind, c.kind) << f.msg;
    EXPECT_NE(f.msg.find(c.where), std::string::npos) << f.msg;
    EXPECT_NE(f.msg.find(c.what), std::string::npos) << f.msg;
  }
  // A directive that contradicts an explicit option is a mismatch.
  sm::TextImportOptions o;
  o.units = sm::LengthUnit::A;
  EXPECT_EQ(parse_fail("units m\nradius 1e-6\n1 0 0 0\n", o).kind, ErrorKind::Mismatch);
  sm::TextImportOptions r;
  r.radius_m = 1e-6;
  EXPECT_EQ(parse_fail("radius 5e-7\n1 0 0 0\n", r).kind, ErrorKind::Mismatch);
  // The overlap bound is the option's: 1.5 a apart passes with max_overlap = 0.3 (bound 1.4 a).
  sm::TextImportOptions loose;
  loose.geometry.max_overlap = 0.3;
  EXPECT_EQ(parse_fail("1 0 0 0\n1 1.5 0 0\n", loose).kind, ErrorKind::Internal);
}

TEST(MorphologyText, MissingFileIsAnInputError) {
  try {
    sm::read_aggregate_text("/nonexistent/dir/agg.txt", {});
    FAIL() << "no error";
  } catch (const shearagg::Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/agg.txt"), std::string::npos);
  }
}
