#pragma once
/// @file intruder_spec.hpp
/// An intruder of a flight: its id and its true motion through the air.

#include <deconflict/model/intruder_motion.hpp>

#include <string>

namespace deconflict::sim {

struct IntruderSpec {
  std::string id;
  model::IntruderMotion motion;
};

}  // namespace deconflict::sim
