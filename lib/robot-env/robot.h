// Robots: the three body models, a robot's pose, motor commands, exact arc
// kinematics over one control step and collisions (which undo the move).
#pragma once
#include <vector>

#include "scene.h"
#include "world.h"

namespace evo {

constexpr double kControlStep = 0.1;  // s
constexpr double kPi = 3.14159265358979323846;

enum class Model { Khepera = 0, EPuck = 1, MarXbot = 2 };

struct RobotModel {
    const char* name;
    double radius;  // mm
    double axle;    // mm, distance between the wheels
    double vmax;    // mm/s, default maximum wheel speed
};

const RobotModel& robot_model(Model m);

struct Robot {
    Model model;
    double radius, axle, vmax;
    double x = 0.0, y = 0.0, theta = 0.0;  // mm, rad in [0, 2pi)
    int motor_mode = 0;                    // 0: one command per wheel; 1: speed + steering
    double red = 0.0, green = 0.0, blue = 0.0;
    // cos and sin of theta, kept by place and arc_move: a turn starts from them and the
    // infrared bearings are rotated by them, so a step needs one sincos.
    double cos_theta = 1.0, sin_theta = 0.0;

    Robot() : Robot(Model::Khepera) {}
    explicit Robot(Model m);
    void place(double x_, double y_, double theta_);
};

struct WheelSteps {
    double left, right;  // mm travelled by each wheel during one control step
};

// Motor commands to wheel displacements (the task decides whether they are clipped).
WheelSteps wheel_steps(const Robot& r, double a0, double a1);

// Exact motion along the arc the two wheel displacements describe.
void arc_move(Robot& r, WheelSteps w);

double wrap_angle_2pi(double a);   // to [0, 2pi)
double wrap_angle_pi(double a);    // to [-pi, pi)

// What robot `index` overlaps: 0 nothing, -(scene object index + 1) a wall/cylinder, or
// (other robot index + 1). The last overlapping item in the scan order (objects, then
// robots) is reported.
int collision(const Scene& scene, const std::vector<Robot>& robots, int index);

// Applies the commands to robot `index`; if the new pose overlaps anything the robot
// goes back to its old pose. Returns the collision code.
int move_robot(const Scene& scene, std::vector<Robot>& robots, int index, double a0, double a1);

}  // namespace evo
