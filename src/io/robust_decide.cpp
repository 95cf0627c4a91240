// The stateful decision service of es-robust (include/deconflict/io/decide.hpp, docs/design.md section 6.4).
#include <deconflict/io/decide.hpp>

#include <deconflict/strategies/es_robust.hpp>

#include "json_line.hpp"

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace deconflict::io {

namespace {
using namespace line;

// Tracks and intruders one session holds at once (the strategy's buffers are sized for them once).
constexpr std::size_t kSessionIntruders = 64;

const char* modelName(robust::MotionModel m) {
  switch (m) {
    case robust::MotionModel::kConstantVelocity: return "cv";
    case robust::MotionModel::kConstantTurn: return "ct";
    case robust::MotionModel::kConstantAcceleration: return "ca";
  }
  return "cv";
}
}  // namespace

struct RobustDecideSession::State {
  json params;                   // the first line's params and plan, which every later line must repeat or omit
  json plan;
  double t0_s = 0.0;             // the first line's time: the plan's time origin
  double last_t_s = 0.0;
  core::AvoidanceParams avoidance;
  std::optional<strategies::EsRobustStrategy> strategy;
  std::map<std::string, int> ids;  // intruder id -> track key, assigned on first sight
  std::vector<std::string> names;  // track key -> id
  std::vector<core::IntruderState> reports;
};

RobustDecideSession::RobustDecideSession() : state_(std::make_unique<State>()) {}
RobustDecideSession::~RobustDecideSession() = default;
RobustDecideSession::RobustDecideSession(RobustDecideSession&&) noexcept = default;
RobustDecideSession& RobustDecideSession::operator=(RobustDecideSession&&) noexcept = default;

std::string RobustDecideSession::line(const std::string& text, int line_number) {
  State& st = *state_;
  try {
    const json input = parseObject(text);
    checkKeys(input, "", {"id", "t_s", "ownship", "intruders", "params", "plan"});
    if (!input.contains("t_s")) throw LineError{"t_s", "missing (a stateful session needs the time of every line)"};
    const double t = number(input["t_s"], "t_s", kTimeBound);
    const OwnshipLine own = ownship(input, {"position_m", "velocity_mps", "bank_deg"});
    double bank_rad = 0.0;
    if (input["ownship"].contains("bank_deg")) {
      const double deg = number(input["ownship"]["bank_deg"], "ownship.bank_deg");
      if (!(std::abs(deg) < 90.0)) throw LineError{"ownship.bank_deg", "must be in (-90, 90), got " + detail::num(deg)};
      bank_rad = degToRad(deg);
    }
    const std::vector<IntruderLine> intruders = line::intruders(input);
    if (intruders.size() > kSessionIntruders) {
      throw LineError{"intruders", std::to_string(intruders.size()) + " intruders, more than the session's " +
                                       std::to_string(kSessionIntruders)};
    }

    if (!st.strategy) {
      // The first good line opens the session: its params and plan (default: the ownship's state now, straight on)
      // hold for every later line.
      st.avoidance = avoidanceParams(input);
      strategies::StrategyContext context;
      Vec3 plan_p = own.position_m, plan_v = own.velocity_mps;
      double plan_rate = 0.0;
      if (input.contains("plan")) {
        const json& pj = object(input, "", "plan");
        checkKeys(pj, "plan", {"position_m", "velocity_mps", "heading_rate_rad_s", "heading_rate_deg_s"});
        plan_p = vec3(pj, "plan", "position_m", kPositionBound);
        plan_v = vec3(pj, "plan", "velocity_mps", kSpeedBound);
        if (!(plan_v.norm() > 0.0)) throw LineError{"plan.velocity_mps", "speed must be > 0, got 0"};
        // In radians as scenario files give it, or in degrees; one of the two.
        if (pj.contains("heading_rate_rad_s") && pj.contains("heading_rate_deg_s"))
          throw LineError{"plan", "heading_rate_rad_s and heading_rate_deg_s both given; give one"};
        if (pj.contains("heading_rate_rad_s"))
          plan_rate = number(pj["heading_rate_rad_s"], "plan.heading_rate_rad_s", kTurnRateBound);
        if (pj.contains("heading_rate_deg_s"))
          plan_rate = degToRad(number(pj["heading_rate_deg_s"], "plan.heading_rate_deg_s", detail::kTurnRateDegBound));
      }
      context.plan = core::PlannedPath(plan_p, plan_v, plan_rate);
      context.guidance.avoidance = st.avoidance;
      context.guidance.t_sam_s = 1.0;
      context.limits.climb_max_rad = st.avoidance.climb_max_rad;
      context.limits.dive_max_rad = st.avoidance.dive_max_rad;
      context.max_intruders = kSessionIntruders;
      // The volume its tube test keeps (robust::Planner::setVolume); r_safe's sphere by default.
      context.well_clear = core::WellClearVolume::sphere(st.avoidance.r_safe_m);
      if (input.contains("params") && input["params"].is_object() && input["params"].contains("well_clear")) {
        core::WellClearVolume nmac;
        readWellClear(input["params"]["well_clear"], "params.well_clear", context.well_clear, nmac);
        if (context.well_clear.kind == core::VolumeKind::kSphere) context.well_clear = core::WellClearVolume::sphere(st.avoidance.r_safe_m);
      }
      try {
        st.strategy.emplace(context);
      } catch (const std::invalid_argument& e) {
        throw LineError{"params", e.what()};
      }
      st.params = input.contains("params") ? input["params"] : json(nullptr);
      st.plan = input.contains("plan") ? input["plan"] : json(nullptr);
      st.t0_s = t;
      st.last_t_s = t - 1.0;  // anything before the first line
    } else {
      if (input.contains("params") && input["params"] != st.params) {
        throw LineError{"params", "cannot change within a session (the first line's hold)"};
      }
      if (input.contains("plan") && input["plan"] != st.plan) {
        throw LineError{"plan", "cannot change within a session (the first line's holds)"};
      }
      if (!(t > st.last_t_s)) {
        throw LineError{"t_s", "must be after the previous line's t_s = " + detail::num(st.last_t_s) + ", got " +
                                   detail::num(t) + " (nothing changed)"};
      }
    }

    // Intruder ids to track keys; a new id takes the next key only once the line is known to be good.
    st.reports.clear();
    int next = static_cast<int>(st.names.size());
    std::vector<std::pair<std::string, int>> fresh;
    for (const IntruderLine& b : intruders) {
      const auto it = st.ids.find(b.id);
      int key;
      if (it != st.ids.end()) {
        key = it->second;
      } else {
        key = next++;
        fresh.emplace_back(b.id, key);
      }
      core::IntruderState s;
      s.position_m = b.position_m;
      s.velocity_mps = b.velocity_mps;
      s.id = key;
      st.reports.push_back(s);
    }

    core::StrategyInput in;
    in.t_s = t - st.t0_s;
    in.own.position_m = own.position_m;
    in.own.velocity_mps = own.velocity_mps;
    in.bank_rad = bank_rad;
    in.intruders = st.reports;
    core::StrategyOutput out;
    try {
      out = st.strategy->decide(in);
    } catch (const std::invalid_argument& e) {
      throw LineError{"decide", e.what()};
    }
    for (const auto& [id, key] : fresh) {
      st.ids.emplace(id, key);
      st.names.push_back(id);
    }
    st.last_t_s = t;

    const strategies::EsRobustTelemetry& tel = st.strategy->telemetry();
    ojson o;
    if (input.contains("id")) o["id"] = input["id"];
    o["t_s"] = t;
    o["conflict"] = out.conflict;
    o["phase"] = std::string(core::toString(out.phase));
    o["alert_threshold_m"] = st.avoidance.alertThreshold();
    o["return_margin_m"] = std::isfinite(tel.return_margin_m) ? ojson(tel.return_margin_m) : ojson(nullptr);
    ojson cmd;
    cmd["heading_rad"] = out.heading_rad;
    cmd["elevation_rad"] = out.elevation_rad;
    cmd["speed_mps"] = out.speed_mps;
    cmd["heading_deg"] = radToDeg(out.heading_rad);
    cmd["elevation_deg"] = radToDeg(out.elevation_rad);
    cmd["mode"] = std::string(core::toString(out.mode));
    cmd["status"] = std::string(core::toString(out.status));
    if (out.phase == core::Phase::kAvoiding) cmd["predicted_margin_m"] = tel.plan.margin_m;
    cmd["velocity_mps"] = vecJson(velocityFrom(out.speed_mps, out.heading_rad, out.elevation_rad));
    o["command"] = cmd;
    ojson tracks = ojson::array();
    for (const robust::MotionEstimate& e : st.strategy->tracker().estimates()) {
      ojson tj;
      tj["id"] = st.names[static_cast<std::size_t>(e.id)];
      tj["last_report_t_s"] = e.t_s + st.t0_s;
      tj["reports"] = e.reports;
      ojson w;
      for (std::size_t m = 0; m < robust::kMotionModels; ++m) w[modelName(static_cast<robust::MotionModel>(m))] = e.weight[m];
      tj["model_weights"] = w;
      tj["turn_rate_rad_s"] = e.turn_rate_rad_s;
      tj["acceleration_mps2"] = vecJson(e.acceleration_mps2);
      tracks.push_back(tj);
    }
    o["tracks"] = tracks;
    return o.dump();
  } catch (const LineError& e) {
    return errorLine(line_number, e.field, e.what);
  } catch (const std::exception& e) {
    return errorLine(line_number, "decide", e.what());
  }
}

}  // namespace deconflict::io
