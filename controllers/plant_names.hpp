// The plant's names (core/plant/) as the controllers use them, unqualified: a strategy's plant
// argument is called `plant`, which would hide the namespace of the same name.
#pragma once

#include "core/plant/operating_point.hpp"
#include "core/plant/vehicle_plant.hpp"

namespace hhv::ctl {

using plant::DriveMode;
using plant::kDriveModeCount;
using plant::kInf;
using plant::kMaxGears;
using plant::Mode;
using plant::OperatingPoint;
using plant::StepPhysics;
using plant::VehiclePlant;

}  // namespace hhv::ctl
