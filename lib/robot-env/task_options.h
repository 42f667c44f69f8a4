// What an experiment may change in every robot task ([TASK] options); the defaults are
// the reference toolkit's task.
#pragma once
#include "ir_model.h"

namespace evo {

struct RobotTaskOptions {
    IrRows ir_rows = IrRows::Original;  // how the infrared tables are read
    bool clip_actions = false;          // clip the wheel commands to [low, high]
};

}  // namespace evo
