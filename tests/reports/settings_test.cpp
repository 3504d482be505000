// In-process tests of a study's settings and work split (reports/settings.hpp, shards.hpp): the
// configuration list and its errors, each configuration's activation, the detail and doublet
// speeds make_settings derives from a sweep, the settings' JSON round trip (and the form of
// folders written before --altitude-m), the interference overrides, and the shards: K of N
// partition the configurations exactly, in order, and "K/N" is parsed strictly.
//
// The finer split into units (reports/units.hpp plan_units) is tested in units_test.cpp; its
// effect (byte-identical folders for any --jobs) end to end in study_cli_test.cpp.

#include "reports/settings.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/aircraft.hpp"
#include "model/units.hpp"
#include "reports/format.hpp"
#include "reports/shards.hpp"
#include "test_errors.hpp"

namespace heliwake::test::settings_unit {

using namespace heliwake::reports;
using Names = std::vector<std::string>;

using heliwake::test::error_of;

TEST(StudySettings, ConfigurationsAreParsedIntoCanonicalOrder) {
  EXPECT_EQ(parse_configs("all,off,ht"), (Names{"off", "ht", "all"}));
  EXPECT_EQ(parse_configs("cw,tb,tr,vf,ht,all,off"),
            (Names{"off", "ht", "vf", "tr", "tb", "cw", "all"}));
  EXPECT_EQ(parse_configs("vf"), (Names{"vf"}));
  EXPECT_EQ(error_of([] { parse_configs("off,xx"); }),
            "--configs: 'xx' is not one of off, ht, vf, tr, tb, cw, all");
  EXPECT_EQ(error_of([] { parse_configs("off,,ht"); }),
            "--configs: '' is not one of off, ht, vf, tr, tb, cw, all");
  EXPECT_EQ(error_of([] { parse_configs("off,"); }),  // a trailing comma: an empty entry too
            "--configs: '' is not one of off, ht, vf, tr, tb, cw, all");
  EXPECT_EQ(error_of([] { parse_configs(","); }),
            "--configs: '' is not one of off, ht, vf, tr, tb, cw, all");
  EXPECT_EQ(error_of([] { parse_configs("OFF"); }),
            "--configs: 'OFF' is not one of off, ht, vf, tr, tb, cw, all");
  EXPECT_EQ(error_of([] { parse_configs("off,ht,off"); }), "--configs: 'off' is given twice");
  EXPECT_EQ(error_of([] { parse_configs(""); }), "--configs: no configuration given");
}

TEST(StudySettings, EachConfigurationActivatesItsComponents) {
  for (double a : {1.0, 0.25}) {
    EXPECT_EQ(config_activation("off", a).a, model::WakeActivation::off().a);
    EXPECT_EQ(config_activation("all", a).a, model::WakeActivation::all(a).a);
    for (int k = 0; k < model::kWakeTargetCount; ++k) {
      const auto w = config_activation(kConfigNames[static_cast<std::size_t>(k) + 1], a);
      for (int j = 0; j < model::kWakeTargetCount; ++j)
        EXPECT_EQ(w.a[static_cast<std::size_t>(j)], j == k ? a : 0.0)
            << kConfigNames[static_cast<std::size_t>(k) + 1] << " target " << j;
    }
  }
  // The names agree with the model's wake targets (ht, vf, tr, tb, cw).
  for (int k = 0; k < model::kWakeTargetCount; ++k)
    EXPECT_EQ(kConfigNames[static_cast<std::size_t>(k) + 1],
              model::kWakeTargetNames[static_cast<std::size_t>(k)]);
  EXPECT_EQ(error_of([] { (void)config_activation("ht+vf"); }),
            "unknown wake configuration 'ht+vf' (off, ht, vf, tr, tb, cw, all)");
}

TEST(StudySettings, DetailAndDoubletSpeedsFollowTheSweep) {
  // The paper's 0, 20, 40, 60 kt that are in the sweep; doublets at 40 kt.
  StudySettings s = make_settings({0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120, 130, 140},
                                  {"off", "all"});
  EXPECT_EQ(s.detail_speeds_kt, (std::vector<double>{0, 20, 40, 60}));
  EXPECT_EQ(s.doublet_speed_kt, 40.0);
  EXPECT_EQ(s.configs, (Names{"off", "all"}));
  // Sorted; 40 kt not swept: the nearest speed, the lower one on a tie.
  s = make_settings({60, 0, 20}, {"off"});
  EXPECT_EQ(s.sweep_speeds_kt, (std::vector<double>{0, 20, 60}));
  EXPECT_EQ(s.detail_speeds_kt, (std::vector<double>{0, 20, 60}));
  EXPECT_EQ(s.doublet_speed_kt, 20.0);
  EXPECT_EQ(make_settings({50, 30}, {"off"}).doublet_speed_kt, 30.0);
  EXPECT_EQ(make_settings({45, 30}, {"off"}).doublet_speed_kt, 45.0);
  // No paper speed in the sweep: every sweep speed is a detail speed.
  s = make_settings({90, 70}, {"ht"});
  EXPECT_EQ(s.detail_speeds_kt, (std::vector<double>{70, 90}));
  EXPECT_EQ(s.doublet_speed_kt, 70.0);
  EXPECT_EQ(error_of([] { make_settings({}, {"off"}); }), "a study needs at least one speed");
  EXPECT_EQ(error_of([] { make_settings({0}, {}); }), "a study needs at least one configuration");
  // Defaults (docs/formats.md): level flight at sea level, the case's interference model.
  s = make_settings({0}, {"off"});
  EXPECT_EQ(s.linearization_method, "region");
  EXPECT_EQ(s.bode_points, 121);
  EXPECT_EQ(s.locus_steps, 11);
  EXPECT_EQ(s.climb_deg, 0.0);
  EXPECT_EQ(s.altitude_m, 0.0);
  EXPECT_EQ(s.interference, "");
  EXPECT_EQ(s.transport_delay, "");
}

TEST(StudySettings, JsonRoundTripAndFoldersOfEarlierVersions) {
  StudySettings s = make_settings({0, 20, 40}, {"off", "ht", "all"});
  const Json level = settings_to_json(s);
  // Level flight keeps the paper study's settings text: no flight_condition, no overrides.
  EXPECT_FALSE(level.contains("flight_condition"));
  EXPECT_FALSE(level.contains("interference"));
  EXPECT_FALSE(level.contains("transport_delay"));
  EXPECT_EQ(dump_json(settings_to_json(settings_from_json(level))), dump_json(level));
  s.climb_deg = -2.5;
  s.sideslip_deg = 10;
  s.turn_rate_deg_s = 3;
  s.altitude_m = 1500;
  s.interference = "helisim";
  s.transport_delay = "convection";
  s.bode_points = 31;
  const Json j = settings_to_json(s);
  const StudySettings back = settings_from_json(Json::parse(dump_json(j)));
  EXPECT_EQ(dump_json(settings_to_json(back)), dump_json(j));
  EXPECT_EQ(back.climb_deg, -2.5);
  EXPECT_EQ(back.altitude_m, 1500.0);
  EXPECT_EQ(back.interference, "helisim");
  EXPECT_EQ(back.transport_delay, "convection");
  EXPECT_EQ(back.bode_points, 31);
  // A folder written before --altitude-m has no altitude: sea level.
  Json old = j;
  old["flight_condition"].erase("altitude_m");
  EXPECT_EQ(settings_from_json(old).altitude_m, 0.0);
  EXPECT_EQ(settings_from_json(old).climb_deg, -2.5);
  // A settings object without a required field is refused (nlohmann out_of_range).
  Json broken = j;
  broken.erase("configs");
  EXPECT_THROW(settings_from_json(broken), Json::out_of_range);
  // The trim condition of a point: the settings' angles in radians, the speed in m/s.
  const trim::FlightCondition c = back.condition(40.0);
  EXPECT_DOUBLE_EQ(c.airspeed_m_s, 40.0 * kKnot);
  EXPECT_DOUBLE_EQ(c.flight_path_rad, -2.5 * kDeg);
  EXPECT_DOUBLE_EQ(c.sideslip_rad, 10.0 * kDeg);
  EXPECT_DOUBLE_EQ(c.turn_rate_rad_s, 3.0 * kDeg);
  EXPECT_EQ(c.altitude_m, 1500.0);
}

TEST(StudySettings, InterferenceOverridesAndTheirErrors) {
  model::Aircraft a;
  a.wake.interference.model = model::InterferenceModel::paper;
  a.wake.interference.transport_delay = false;
  StudySettings s = make_settings({0}, {"ht"});
  EXPECT_EQ(with_interference(a, s).wake.interference.model, model::InterferenceModel::paper);
  s.interference = "helisim";
  EXPECT_EQ(with_interference(a, s).wake.interference.model, model::InterferenceModel::helisim);
  s.interference = "immersed";
  EXPECT_EQ(with_interference(a, s).wake.interference.model, model::InterferenceModel::immersed);
  s.transport_delay = "convection";
  EXPECT_TRUE(with_interference(a, s).wake.interference.transport_delay);
  a.wake.interference.transport_delay = true;
  s.transport_delay = "off";
  EXPECT_FALSE(with_interference(a, s).wake.interference.transport_delay);
  s.interference = "Paper";
  EXPECT_EQ(error_of([&] { (void)with_interference(a, s); }),
            "--interference: 'Paper' is not paper, helisim or immersed");
  s.interference = "";
  s.transport_delay = "on";
  EXPECT_EQ(error_of([&] { (void)with_interference(a, s); }),
            "--transport-delay: 'on' is not off or convection");
}

TEST(Shards, KOfNPartitionTheConfigurationsExactlyAndInOrder) {
  const Names all(kConfigNames.begin(), kConfigNames.end());
  for (const Names& configs : {all, Names{"off", "ht", "all"}, Names{"vf"}}) {
    for (int n = 1; n <= 9; ++n) {
      std::vector<int> owner(configs.size(), 0);
      for (int k = 1; k <= n; ++k) {
        const Names shard = shard_configs(configs, k, n);
        // Positions congruent to K - 1 modulo N, in the given order.
        Names expected;
        for (std::size_t i = static_cast<std::size_t>(k - 1); i < configs.size();
             i += static_cast<std::size_t>(n))
          expected.push_back(configs[i]);
        EXPECT_EQ(shard, expected) << k << "/" << n;
        for (const auto& c : shard)
          ++owner[static_cast<std::size_t>(std::find(configs.begin(), configs.end(), c) -
                                           configs.begin())];
      }
      // Every configuration in exactly one shard.
      for (std::size_t i = 0; i < configs.size(); ++i)
        EXPECT_EQ(owner[i], 1) << configs[i] << " in " << owner[i] << " shards of " << n;
    }
  }
  EXPECT_EQ(error_of([&] { (void)shard_configs(all, 0, 3); }),
            "--shard: K/N needs 1 <= K <= N (got 0/3)");
  EXPECT_EQ(error_of([&] { (void)shard_configs(all, 4, 3); }),
            "--shard: K/N needs 1 <= K <= N (got 4/3)");
  EXPECT_EQ(error_of([&] { (void)shard_configs(all, 1, 0); }),
            "--shard: K/N needs 1 <= K <= N (got 1/0)");
}

TEST(Shards, KOverNIsParsedStrictly) {
  EXPECT_EQ(parse_shard("2/3"), (std::pair<int, int>{2, 3}));
  EXPECT_EQ(parse_shard("1/1"), (std::pair<int, int>{1, 1}));
  EXPECT_EQ(parse_shard("12/12"), (std::pair<int, int>{12, 12}));
  for (const char* bad : {"abc", "2", "/3", "2/", "1/3x", "1//3", "1/3/3", "x/3", "1.5/3",
                          "99999999999/3", "", "+1/3", "1/+3", " 1/3", "1/ 3", "-1/3"})
    EXPECT_EQ(error_of([&] { (void)parse_shard(bad); }),
              "--shard: '" + std::string(bad) + "' is not K/N (e.g. 2/3)")
        << bad;
  EXPECT_EQ(error_of([] { (void)parse_shard("0/3"); }), "--shard: K/N needs 1 <= K <= N (got 0/3)");
  EXPECT_EQ(error_of([] { (void)parse_shard("4/3"); }), "--shard: K/N needs 1 <= K <= N (got 4/3)");
}

}  // namespace heliwake::test::settings_unit
