#include "locomotor_batch.h"

#include <stdexcept>

namespace evo {

SlotNetwork::SlotNetwork(const EvonetDef& def)
    : net_(def), input_(def.ninputs), output_(def.noutputs) {
    if (def.nnetworks != 1) throw std::logic_error("SlotNetwork: one network per slot");
    net_.setInput(input_.data());
    net_.setOutput(output_.data());
}

void SlotNetwork::set_normalization(double* normvector) {
    if (!net_.normalizes() || !normvector) return;
    net_.setNormalization(normvector);
    net_.setNormalizationVectors();
}

void SlotNetwork::start_job(const double* params, uint64_t seed) {
    net_.setGenotype(const_cast<double*>(params));   // read only: initWeights is never called
    net_.seed(seed);
}

void SlotNetwork::start_episode(bool gather, bool first_gathered) {
    net_.resetNet();
    if (gather) {
        if (first_gathered) {
            const std::vector<double> zeros(net_.ninputs(), 0.0);
            net_.setNormalizationStats(zeros.data(), zeros.data(), 0.0);
        }
        net_.normphase(1);
    }
    gathering_ = gather;
}

void SlotNetwork::end_episode() {
    if (gathering_) net_.normphase(0);
    gathering_ = false;
}

void SlotNetwork::statistics(LocomotorJobResult& r) const {
    r.sum.assign(net_.ninputs(), 0.0);
    r.sumsq.assign(net_.ninputs(), 0.0);
    net_.getNormalizationStats(r.sum.data(), r.sumsq.data(), &r.count);
}

LocomotorBatch::LocomotorBatch(const mjModel* model, Robot robot, const LocomotorOptions& options,
                               const EvonetDef& def, int slots)
    : nq_(model->nq), nv_(model->nv) {
    if (slots < 1) throw std::invalid_argument("LocomotorBatch: slots must be >= 1");
    slots_.resize(slots);
    for (Slot& s : slots_) {
        s.robot = std::make_unique<Locomotor>(model, robot, options);
        s.net = std::make_unique<SlotNetwork>(def);
        s.obs.resize(s.robot->nobs());
    }
    if (def.ninputs != slots_[0].robot->nobs() || def.noutputs != slots_[0].robot->nu())
        throw std::invalid_argument("LocomotorBatch: the network does not fit the robot");
}

void LocomotorBatch::start_job(Slot& s, const LocomotorJob* jobs, int j) {
    s.job = j;
    s.trial = 0;
    s.job_return = 0.0;
    s.job_steps = 0;
    s.unstable = 0;
    s.gathered = false;
    s.net->start_job(jobs[j].params, jobs[j].seed);
    start_episode(s, jobs[j]);
}

void LocomotorBatch::start_episode(Slot& s, const LocomotorJob& job) {
    const bool gather = job.gather[s.trial] != 0;
    s.net->start_episode(gather, gather && !s.gathered);
    s.gathered = s.gathered || gather;
    s.robot->reset(job.qpos + static_cast<long>(s.trial) * nq_, job.qvel + static_cast<long>(s.trial) * nv_,
                   s.obs.data());
    s.episode_return = 0.0;
    s.steps = 0;
}

bool LocomotorBatch::end_episode(Slot& s, const LocomotorJob& job, LocomotorJobResult& result) {
    s.net->end_episode();
    s.job_return += s.episode_return;
    s.job_steps += s.steps;
    if (++s.trial < job.ntrials) {
        start_episode(s, job);
        return true;
    }
    result.fitness = s.job_return / job.ntrials;
    result.steps = s.job_steps;
    result.unstable = s.unstable;
    result.gathered = s.gathered;
    if (s.gathered) s.net->statistics(result);
    return false;
}

void LocomotorBatch::run(const LocomotorJob* jobs, int njobs, int maxsteps, double* normvector,
                         LocomotorJobResult* results) {
    QuietMujoco quiet;
    int next = 0, busy = 0;
    for (Slot& s : slots_) {
        s.net->set_normalization(normvector);
        s.job = -1;
        if (next < njobs) {
            start_job(s, jobs, next++);
            ++busy;
        }
    }
    while (busy > 0) {
        for (Slot& s : slots_) {
            if (s.job < 0) continue;
            float* in = s.net->input();
            for (size_t i = 0; i < s.obs.size(); ++i) in[i] = static_cast<float>(s.obs[i]);
            s.net->update();
        }
        for (Slot& s : slots_) {
            if (s.job < 0) continue;
            const LocomotorJob& job = jobs[s.job];
            const StepOutcome o = s.robot->step(s.net->output(), s.obs.data());
            ++s.steps;
            if (o.unstable) ++s.unstable;
            else s.episode_return += o.reward;
            if (!(o.unstable || o.terminated || s.steps >= maxsteps)) continue;
            if (end_episode(s, job, results[s.job])) continue;
            s.job = -1;
            if (next < njobs) start_job(s, jobs, next++);
            else --busy;
        }
    }
}

}  // namespace evo
