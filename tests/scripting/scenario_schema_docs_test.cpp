// scripting/scenario_schema_docs: the schema's reference is what the loader reads and checks.
// Every field read has a meaning and every meaning a field; the range the page prints is the
// range the loader enforces: each documented bound, and a step either side, through the
// loader.
#include "scripting/scenario_schema_docs.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "scripting/scenario_loader.hpp"

namespace tiltops::scripting {
namespace {

const ScenarioFieldDoc* Find(const std::string& path) {
  static const std::vector<ScenarioFieldDoc> docs = ScenarioFieldDocs();
  for (const ScenarioFieldDoc& d : docs) {
    if (d.path == path) return &d;
  }
  return nullptr;
}

// The default scenario with `path` set to v: { extends = "koreasat_i2", a = { b = v } }.
std::string WithField(const std::string& path, double v) {
  std::string open, close;
  std::size_t start = 0;
  for (std::size_t dot = path.find('.'); dot != std::string::npos; dot = path.find('.', start)) {
    open += path.substr(start, dot - start) + " = { ";
    close += " }";
    start = dot + 1;
  }
  return fmt::format("return {{ extends = \"koreasat_i2\", {}{} = {:.17g}{} }}", open, path.substr(start), v, close);
}

// Whether the loader takes `path` = v; a refusal must name the field.
bool Accepted(const std::string& path, double v) {
  try {
    (void)LoadScenarioString(WithField(path, v), "bounds.lua");
    return true;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    return false;
  }
}

TEST(ScenarioSchemaDocs, EveryFieldReadHasAMeaningAndEveryMeaningAField) {
  EXPECT_EQ(UndocumentedScenarioFields(), std::vector<std::string>{});
  EXPECT_EQ(StaleScenarioMeanings(), std::vector<std::string>{});
  EXPECT_GT(ScenarioFieldDocs().size(), 100u);
}

TEST(ScenarioSchemaDocs, TypesUnitsAndDefaultsComeFromTheReader) {
  const ScenarioFieldDoc* ix = Find("spacecraft.inertia_kgm2.Ix");
  ASSERT_NE(ix, nullptr);
  EXPECT_EQ(ix->type, "number");
  EXPECT_EQ(ix->unit, "kg·m²");
  EXPECT_TRUE(ix->required);
  EXPECT_EQ(ix->range, "[1, 1e+06]");  // the reader's > 0, narrowed by the model's bound
  const ScenarioFieldDoc* h = Find("initial.h_Nms");
  ASSERT_NE(h, nullptr);
  EXPECT_FALSE(h->required);
  EXPECT_EQ(h->fallback, "spacecraft.wheel.h_nominal_Nms");
  const ScenarioFieldDoc* law = Find("control.torquer.law");
  ASSERT_NE(law, nullptr);
  EXPECT_EQ(law->type, "one of \"paper\", \"momentum\"");
  const ScenarioFieldDoc* factor = Find("faults[].factor");  // read only for some kinds: the walk covers them
  ASSERT_NE(factor, nullptr);
  EXPECT_FALSE(factor->numeric_range) << factor->range;       // its range depends on the kind
  ASSERT_NE(Find("stations[].program_step_s"), nullptr);
}

TEST(ScenarioSchemaDocs, DocumentedBoundsAreTheLoadersBounds) {
  int bounds = 0;
  for (const char* path : {"spacecraft.torquer.skew_deg", "spacecraft.pivot.rate_max_deg_s", "environment.field_Bz_nT",
                           "orbit.dut1_s", "orbit.xp_arcsec", "service.beam.beamwidth_3dB_deg",
                           "tolerances.settle_s", "control.torquer.threshold_deg", "sensors.earth_sensor_noise_var_rad2",
                           "sensors.telemetry_period_s", "integrator.rtol"}) {
    // The reader's range narrowed by the model's (sim/scenario_validation.hpp): the loader's whole range.
    const ScenarioFieldDoc* d = Find(path);
    ASSERT_NE(d, nullptr) << path;
    ASSERT_TRUE(d->numeric_range) << path << ": " << d->range;
    for (const auto& [bound, closed, inward] : {std::tuple{d->lo, d->lo_closed, 1.0}, std::tuple{d->hi, d->hi_closed, -1.0}}) {
      if (!std::isfinite(bound)) continue;
      const double step = 1e-6 * std::max(1.0, std::abs(bound));
      EXPECT_EQ(Accepted(path, bound), closed) << path << " = " << bound << " (" << d->range << ")";
      EXPECT_TRUE(Accepted(path, bound + inward * step)) << path << " just inside " << d->range;
      EXPECT_FALSE(Accepted(path, bound - inward * step)) << path << " just outside " << d->range;
      ++bounds;
    }
  }
  EXPECT_GE(bounds, 18);
  // Both ranges in one: the reader's "> 0" and the model's [0, 10] deg/s.
  EXPECT_EQ(Find("spacecraft.pivot.rate_max_deg_s")->range, "(0, 10]");
  EXPECT_EQ(Find("environment.field_Bz_nT")->range, "[-1e+05, 1e+05]");
}

TEST(ScenarioSchemaDocs, PageShowsEveryFieldInBothForms) {
  for (const bool markdown : {false, true}) {
    const std::string page = ScenarioSchemaReference(markdown);
    for (const ScenarioFieldDoc& d : ScenarioFieldDocs()) {
      if (d.path.starts_with("limits.")) continue;
      EXPECT_NE(page.find(d.path), std::string::npos) << d.path;
    }
    EXPECT_NE(page.find("pivot_disagree"), std::string::npos);  // the limit table
    EXPECT_NE(page.find("torquer_reversed"), std::string::npos);  // the fault kinds
  }
}

}  // namespace
}  // namespace tiltops::scripting
