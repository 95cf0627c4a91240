#pragma once
/// @file deconflict.hpp
/// Umbrella header: the whole public surface of deconflict.

#include <deconflict/types.hpp>
#include <deconflict/geometry.hpp>
#include <deconflict/avoidance.hpp>
#include <deconflict/diagnostics.hpp>
#include <deconflict/plan.hpp>
#include <deconflict/recovery.hpp>
#include <deconflict/guidance.hpp>
#include <deconflict/strategy.hpp>
#include <deconflict/model.hpp>
#include <deconflict/sim.hpp>
#include <deconflict/strategies.hpp>
#include <deconflict/io.hpp>
