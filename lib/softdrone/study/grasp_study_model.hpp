#pragma once
// The grasp model of design studies (thesis Sec. 4.1, Figs. 4-3 to 4-5): each sample is one
// dynamic grasp trial (lib/softdrone/grasp) of the study's trial file picked by the parameter
// "trial", varied by the sample's other parameters (grasp/grasp_variation.hpp):
//   start.x, start.y, start.z   the drone's start relative to the object's centre (m); the
//                               axes not varied keep the trial's first waypoint
//   grasp_speed_m_s             the horizontal speed at the trajectory's grasp waypoint
//   repeat                      a repetition: the start is offset by a uniform random vector in
//                               +-jitter_m, from the study's seed and the repeat number
//   gripper.youngs_modulus      the soft fingers' (Pa)
// Soft fingers run on the study's reduced model of their finger if it names any ("grasp":
// {"rom": FILE or [FILE, ...]}, picked by fingerprint, so the soft and the stiffer gripper of
// one study each find theirs; or "auto": each finger's grasp model, trained once and cached),
// else on the trial's own gripper.rom, else on the full FEM; rigid trials on their hinges. A trial
// whose gripper step fails is a failed row (no physical outcome); the deadline cancels a trial
// between control ticks.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "softdrone/grasp/grasp_variation.hpp"
#include "softdrone/rom/reduced_model.hpp"
#include "softdrone/study/study_evaluator.hpp"
#include "softdrone/study/study_spec.hpp"

namespace softdrone {

// The variation of sample VALUES (SPEC's parameters in order) and which trial it runs.
GraspVariation grasp_sample_variation(const StudySpec& spec, const std::vector<double>& values,
                                      std::size_t* trial = nullptr);

// The model of FILES trained on the finger of GRIPPER (body 0's fingerprint: mesh, material,
// tendons, pins); InputError naming the finger's and every file's fingerprint if none is.
std::shared_ptr<const ReducedModel> grasp_reduced_model_for(
    const std::vector<std::filesystem::path>& files, const FemScene& gripper);

// The soft fingers' model of a trial on GRIPPER: SPEC's files (grasp_reduced_model_for), or
// SPEC's "auto", or the trial's own gripper.rom (a file or "auto", grasp_rom.hpp); none: the
// full FEM.
std::shared_ptr<const ReducedModel> trial_reduced_model(const StudySpec& spec,
                                                        const FemScene& gripper);

// SPEC.metrics of the trial of sample VALUES, and in REASON (if non-null) the outcome's reason
// in words (the row's reason: "the controller diverged before the fingers reached the
// object", ...). Throws DeadlineExceeded (cancelled at the deadline), InputError (a trial that
// cannot be built) or ComputationError (a failed gripper step, with its reason).
std::vector<double> grasp_study_metrics(const StudySpec& spec, const std::vector<double>& values,
                                        const Deadline& deadline, std::string* reason = nullptr);

}  // namespace softdrone
