// The JSON-lines decision service: one stateless ES decision per line (docs/design.md section 6.4).
#include <deconflict/io/decide.hpp>

#include <deconflict/core/alerting.hpp>
#include <deconflict/core/avoidance.hpp>
#include <deconflict/core/bands.hpp>
#include <deconflict/model/fixed_wing.hpp>
#include <deconflict/sim/bands_observer.hpp>
#include <deconflict/io/world.hpp>

#include <nlohmann/json.hpp>

#include "detail.hpp"
#include "json_line.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

namespace deconflict::io {

namespace {
using namespace line;
using detail::num;

std::string_view approachName(core::Approach a) {
  switch (a) {
    case core::Approach::kClosing: return "closing";
    case core::Approach::kReceding: return "receding";
    case core::Approach::kNoRelativeMotion: return "none";
  }
  return "none";
}

// The bands of one manoeuvre, in the contract's names: directions in rad (heading convention), speeds in m/s,
// altitudes in m.
ojson bandsJson(core::BandsSolver& solver, core::Manoeuvre man, const core::OwnshipState& own,
                std::span<const core::IntruderState> intruders) {
  ojson out;
  for (const core::BandDimension dim : core::kBandDimensions) {
    const char* unit = dim == core::BandDimension::kHorizontalDirection ? "rad"
                       : dim == core::BandDimension::kAltitude          ? "m"
                                                                        : "mps";
    ojson list = ojson::array();
    for (const core::Band& b : solver.compute(dim, man, own, intruders)) {
      ojson item;
      item[std::string("lower_") + unit] = b.lower;
      item[std::string("upper_") + unit] = b.upper;
      item["region"] = std::string(core::toString(b.region));
      list.push_back(item);
    }
    out[std::string(core::toString(dim))] = list;
  }
  return out;
}
}  // namespace

std::string decideLine(const std::string& text, int line_number) { return decideLine(text, line_number, false); }

std::string decideLine(const std::string& text, int line_number, bool bands) {
  try {
    const json input = parseObject(text);
    checkKeys(input, "", {"id", "ownship", "intruders", "params"});
    const OwnshipLine own_line = ownship(input, {"position_m", "velocity_mps"});
    core::OwnshipState own;
    own.position_m = own_line.position_m;
    own.velocity_mps = own_line.velocity_mps;
    std::vector<core::IntruderState> intruders;
    std::vector<std::string> ids;
    for (const IntruderLine& b : line::intruders(input)) {
      ids.push_back(b.id);
      core::IntruderState s;
      s.position_m = b.position_m;
      s.velocity_mps = b.velocity_mps;
      intruders.push_back(s);
    }

    const core::AvoidanceParams params = avoidanceParams(input);

    std::vector<core::IntruderAssessment> assessments(intruders.size());
    std::vector<int> priority(intruders.size());
    core::Decision d;
    try {
      d = core::decide(own, intruders, params, core::SideLock{}, assessments, priority);
    } catch (const std::invalid_argument& e) {
      throw LineError{"decide", e.what()};
    }

    // The alert level of each intruder and overall (core/alerting.hpp, DO-365B's levels unless params.alerting):
    // one line is one instant, so no level is in force and no M-of-N history exists; the level is the raw one.
    core::AlertingParams alerting = core::AlertingParams::do365b();
    std::optional<core::WellClearVolume> well_clear;
    core::WellClearVolume nmac = core::WellClearVolume::nmac();
    if (input.contains("params")) {
      const json& pj = input["params"];
      if (pj.contains("alerting")) readAlerting(pj["alerting"], "params.alerting", alerting);
      if (pj.contains("well_clear")) {
        well_clear.emplace();
        readWellClear(pj["well_clear"], "params.well_clear", *well_clear, nmac);
        if (well_clear->kind == core::VolumeKind::kSphere) *well_clear = core::WellClearVolume::sphere(params.r_safe_m);
      }
    }
    const std::vector<int> in_force(intruders.size(), 0);
    std::vector<int> alert_levels(intruders.size(), 0);
    const int alert_level = core::rawAlertLevels(alerting, own, intruders, in_force, alert_levels);

    ojson out;
    if (input.contains("id")) out["id"] = input["id"];
    out["conflict"] = d.conflict;
    out["alert_threshold_m"] = params.alertThreshold();
    ojson list_out = ojson::array();
    for (std::size_t i = 0; i < intruders.size(); ++i) {
      const core::IntruderAssessment& a = assessments[i];
      ojson item;
      item["id"] = ids[i];
      item["tau_s"] = a.approach.tau_s;
      item["miss_m"] = a.approach.miss_m;
      item["r_res_m"] = a.r_res_m;
      item["range_m"] = a.range_m;
      item["conflict"] = a.conflict;
      item["inside"] = a.inside;
      item["approach"] = std::string(approachName(a.approach.approach));
      item["alert_level"] = alert_levels[i];
      // With params.well_clear: the normalised range against it now (< 1: inside; WellClearVolume::ratio).
      if (well_clear) {
        const Vec3 s = intruders[i].position_m - own.position_m, v = intruders[i].velocity_mps - own.velocity_mps;
        item["well_clear_ratio"] = well_clear->ratio(s, v);
        item["well_clear_violated"] = well_clear->violated(s, v);
      }
      list_out.push_back(item);
    }
    out["intruders"] = list_out;
    ojson prio = ojson::array();
    for (std::size_t k = 0; k < d.priority_count && k < priority.size(); ++k) {
      const int i = priority[k];
      if (i >= 0 && static_cast<std::size_t>(i) < ids.size()) prio.push_back(ids[static_cast<std::size_t>(i)]);
    }
    out["priority"] = prio;
    out["most_urgent"] = d.most_urgent >= 0 && static_cast<std::size_t>(d.most_urgent) < ids.size()
                             ? ojson(ids[static_cast<std::size_t>(d.most_urgent)])
                             : ojson(nullptr);
    const core::AvoidanceCommand& c = d.command;
    ojson cmd;
    cmd["heading_rad"] = c.heading_rad;
    cmd["elevation_rad"] = c.elevation_rad;
    cmd["heading_deg"] = radToDeg(c.heading_rad);
    cmd["elevation_deg"] = radToDeg(c.elevation_rad);
    cmd["mode"] = std::string(core::toString(c.mode));
    cmd["status"] = std::string(core::toString(c.status));
    cmd["predicted_min_miss_m"] = c.predicted_min_miss_m;
    cmd["velocity_mps"] = vecJson(velocityFrom(own.velocity_mps.norm(), c.heading_rad, c.elevation_rad));
    out["command"] = cmd;
    out["alert_level"] = alert_level;
    if (bands) {
      // A line has no airframe: the default one's limits, at the ownship's speed (zero speed is refused by decide).
      // The levels the answer's alert_level used (params.alerting, else DO-365B's), bounded by the lookahead.
      core::AlertingParams band_alerting = alerting;
      if (params.lookahead_s > 0.0) band_alerting.lookahead_s = params.lookahead_s;
      core::BandsSolver solver(sim::bandsParamsFor(band_alerting, model::FixedWingLimits{}, own.velocity_mps.norm()),
                               intruders.size());
      out["bands"] = bandsJson(solver, core::Manoeuvre::kInstantaneous, own, intruders);
      out["kinematic_bands"] = bandsJson(solver, core::Manoeuvre::kKinematic, own, intruders);
    }
    if (well_clear) out["well_clear"] = wellClearJson(*well_clear);
    // nlohmann prints doubles as the shortest text that reads back to the same bits: full precision.
    return out.dump();
  } catch (const LineError& e) {
    return errorLine(line_number, e.field, e.what);
  } catch (const std::exception& e) {
    return errorLine(line_number, "decide", e.what());
  }
}

}  // namespace deconflict::io
