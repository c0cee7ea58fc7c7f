// The lab's Tuning tab (lab::Tuner, as the panel drives it: a slice per frame) gives the
// same q and R as magcone-cli tune-q and tune-r on the same preset: the real binary's JSON
// against the lab's result.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "magcone/lab/lab.hpp"

namespace magcone::test {
namespace {

using Json = nlohmann::json;

class CliTuning : public CliTest {};

// Slices until both runs are done (bounded, so a run that never ends fails instead of hanging).
void run_to_end(lab::Lab& lab) {
  for (int frame = 0; frame < 100000 && (lab.tuner().running(lab::TuneKind::kQ) || lab.tuner().running(lab::TuneKind::kR));
       ++frame)
    lab.tune_slice();
  ASSERT_EQ(lab.tuner().state(lab::TuneKind::kQ), lab::TuneState::kDone) << lab.tuner().error(lab::TuneKind::kQ);
  ASSERT_EQ(lab.tuner().state(lab::TuneKind::kR), lab::TuneState::kDone) << lab.tuner().error(lab::TuneKind::kR);
}

TEST_F(CliTuning, LabTuningGivesTheCliQAndR) {
  for (const char* preset : {"rest-spin-tumble", "gyro-errors", "tumble"}) {
    SCOPED_TRACE(preset);
    const Result q = cli({"tune-q", "--preset", preset});
    ASSERT_EQ(q.status, 0) << describe(q);
    const Result r = cli({"tune-r", "--preset", preset, "--quiet"});
    ASSERT_EQ(r.status, 0) << describe(r);
    const Json jq = Json::parse(q.out), jr = Json::parse(r.out);

    lab::Lab lab;
    ASSERT_TRUE(lab.load_preset(preset)) << lab.message();
    lab.start_tuning(lab::TuneKind::kQ);
    lab.start_tuning(lab::TuneKind::kR);
    run_to_end(lab);
    const QTuneResult lq = *lab.tuner().q_result();
    const RTuneResult lr = *lab.tuner().r_result();
    // The JSON prints doubles to round-trip precision: equal to the last bit, within 1e-12
    // relative to leave room for the decimal text.
    EXPECT_NEAR(lq.q_uT2, jq.at("q_uT2").get<double>(), 1e-12 * lq.q_uT2);
    EXPECT_NEAR(lq.spread_uT2, jq.at("spread_uT2").get<double>(), 1e-12 * lq.spread_uT2);
    EXPECT_EQ(lq.steps, jq.at("steps").get<std::size_t>());
    EXPECT_NEAR(lr.r_uT, jr.at("r_uT").get<double>(), 1e-12 * lr.r_uT);
    EXPECT_EQ(lr.samples, jr.at("samples").get<std::size_t>());
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(lr.mean_uT[k], jr.at("mean_uT")[k].get<double>(), 1e-9) << k;
  }
}

// The slicing changed how tune-q runs, not what it gives: the default preset's q and R as
// the one-call Monte Carlo gave them before (magcone-cli of commit fa5c283).
TEST_F(CliTuning, TuneQAndRKeepTheirValuesOnTheDefaultPreset) {
  const Json jq = Json::parse(cli({"tune-q", "--preset", "rest-spin-tumble"}).out);
  EXPECT_NEAR(jq.at("q_uT2").get<double>(), 1.2654090044135155e-07, 1e-9 * 1.27e-7);
  EXPECT_NEAR(jq.at("spread_uT2").get<double>(), 2.372413115119994e-09, 1e-9 * 2.4e-9);
  const Json jr = Json::parse(cli({"tune-r", "--preset", "rest-spin-tumble", "--quiet"}).out);
  EXPECT_NEAR(jr.at("r_uT").get<double>(), 0.4061717214009981, 1e-12);
}

}  // namespace
}  // namespace magcone::test
