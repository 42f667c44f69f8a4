// The reference-API object of a robot task: its description (Model, read-only during an
// episode), one episode's State and the buffers it shares with a network. reset, step,
// observe and render forward to the model, which keeps the task's rules.
#pragma once
#include "task_buffers.h"

namespace evo {

template <class Model, class State>
class RobotTask {
public:
    static constexpr int kInputs = Model::kInputs, kOutputs = Model::kOutputs,
                         kRobots = Model::kRobots;

    template <class... ModelArgs>
    explicit RobotTask(ModelArgs... args) : model_(args...), state_(model_.new_state()) {}
    Model& model() { return model_; }
    auto& options() { return model_.options; }
    State& state() { return state_; }
    TaskBuffers& buffers() { return buf_; }

    void reset() {
        model_.reset(state_, buf_.obs);
        *buf_.done = 0;
    }
    double step() {
        const double reward = model_.step(state_, buf_.act, buf_.obs);
        *buf_.done = state_.done ? 1 : 0;
        return reward;
    }
    bool done() const { return state_.done; }
    void observe() { model_.observe(state_, buf_.obs); }
    // After the state was set by hand: the observation of that state, done cleared.
    void restart() {
        state_.done = false;
        observe();
        *buf_.done = 0;
    }
    int render_records_needed() const { return model_.render_records_needed(); }
    bool render(double* dobj, int capacity_doubles) const {
        return model_.render(state_, dobj, capacity_doubles);
    }

protected:
    Model model_;
    State state_;
    TaskBuffers buf_;
};

}  // namespace evo
