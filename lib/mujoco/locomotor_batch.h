// Many candidates' episodes in one call: K slots, each a robot (Locomotor) and a
// network, play a list of jobs (a candidate's parameters and its episodes) in order;
// a slot that finishes its job takes the next one not yet taken. Every step advances
// all busy slots: their networks, then their physics, rewards and terminations.
//
// A slot plays a job as Policy.rollout plays it in Python: it seeds its network with
// the job's seed (the action noise of the job's episodes then comes from that stream),
// plays the episodes one after the other from the start states handed in, feeds the
// normalisation statistics from the episodes flagged to gather them (starting from zero
// at the job's first such episode) and averages the returns. Nothing of a slot's
// earlier jobs carries over, so a job's numbers do not depend on the number of slots,
// nor on which slot played it.
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "evonet.h"
#include "locomotor.h"

namespace evo {

struct LocomotorJob {
    const double* params;    // the network's parameters (nparams)
    uint64_t seed;           // the network's noise stream (the job's episode seed)
    int ntrials;
    const double* qpos;      // ntrials x nq start positions, drawn by Gymnasium's reset
    const double* qvel;      // ntrials x nv start velocities
    const uint8_t* gather;   // ntrials flags: the episode feeds the statistics
};

struct LocomotorJobResult {
    double fitness = 0.0;    // mean return
    long steps = 0;
    int unstable = 0;        // episodes ended by an unstable simulation
    bool gathered = false;   // statistics below were collected
    std::vector<double> sum, sumsq;
    double count = 0.0;
};

// The network of one slot. Every use of Evonet's interface is here: the slot's code
// below only resets, seeds, updates and asks for statistics.
class SlotNetwork {
public:
    explicit SlotNetwork(const EvonetDef& def);
    float* input() { return input_.data(); }
    const float* output() const { return output_.data(); }
    void set_normalization(double* normvector);   // means then stds, 2 x ninputs
    void start_job(const double* params, uint64_t seed);
    void start_episode(bool gather, bool first_gathered);
    void end_episode();
    void update() { net_.updateNet(); }
    int nparams() const { return net_.computeParameters(); }
    void statistics(LocomotorJobResult& r) const;
private:
    Evonet net_;
    std::vector<float> input_, output_;
    bool gathering_ = false;
};

class LocomotorBatch {
public:
    // `def`: one network (nnetworks 1) of the robot's observation and action sizes.
    LocomotorBatch(const mjModel* model, Robot robot, const LocomotorOptions& options,
                   const EvonetDef& def, int slots);
    int slots() const { return static_cast<int>(slots_.size()); }
    int nparams() const { return slots_[0].net->nparams(); }
    // Plays `jobs` (njobs of them), episodes of at most maxsteps steps; `normvector`:
    // the means and stds every network normalises with (2 x ninputs), or null.
    void run(const LocomotorJob* jobs, int njobs, int maxsteps, double* normvector,
             LocomotorJobResult* results);

private:
    struct Slot {
        std::unique_ptr<Locomotor> robot;
        std::unique_ptr<SlotNetwork> net;
        std::vector<double> obs;       // the robot's float64 observation
        int job = -1, trial = 0, steps = 0;
        double episode_return = 0.0, job_return = 0.0;
        long job_steps = 0;
        int unstable = 0;
        bool gathered = false;
    };
    std::vector<Slot> slots_;
    int nq_, nv_;

    void start_job(Slot& s, const LocomotorJob* jobs, int j);
    void start_episode(Slot& s, const LocomotorJob& job);
    // true while the slot's job has episodes left
    bool end_episode(Slot& s, const LocomotorJob& job, LocomotorJobResult& result);
};

}  // namespace evo
