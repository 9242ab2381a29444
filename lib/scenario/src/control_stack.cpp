#include "ddmr/scenario/control_stack.hpp"

#include "ddmr/control/controller_factory.hpp"

namespace ddmr::scenario {
ControlStack::ControlStack(const Scenario& scenario, const trajectory::ReferenceTable& reference)
    : controller_(control::make_controller(scenario.controller)),
      estimator_(scenario.robot, scenario.estimator),
      tracking_(reference, *controller_, estimator_,
                {scenario.robot.control_geometry(), scenario.robot.wheel_speed_max_rad_s,
                 scenario.tracking}) {}

}  // namespace ddmr::scenario
