#include "conav/sim/stylus_operator.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace conav::sim {

namespace {

int require(const mjModel* m, mjtObj type, const char* name) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) throw MujocoError(std::string("stylus model: no ") + mju_type2Str(type) + " '" + name + "'");
  return id;
}

}  // namespace

StylusOperator::StylusOperator(const core::StylusParams& stylus, const core::PilotParams& pilot, double dt,
                               std::uint64_t seed, const std::string& models_dir)
    : params_(stylus), dt_(dt), pilot_(pilot), seed_(seed), noise_rng_(seed) {
  auto m = loadModelFile((std::filesystem::path(models_dir) / "stylus.xml").string());
  model_ = m.release();
  model_->opt.timestep = dt;  // one stylus step per force-loop tick
  model_->opt.integrator = mjINT_IMPLICIT;
  data_ = mj_makeData(model_);
  const int jx = require(model_, mjOBJ_JOINT, "stylus_x"), jy = require(model_, mjOBJ_JOINT, "stylus_y");
  qx_ = model_->jnt_qposadr[jx];
  qy_ = model_->jnt_qposadr[jy];
  vx_ = model_->jnt_dofadr[jx];
  vy_ = model_->jnt_dofadr[jy];
  range_x_ = model_->jnt_range[2 * jx + 1];
  range_y_ = model_->jnt_range[2 * jy + 1];
  spring_x_ = model_->jnt_stiffness[jx];
  spring_y_ = model_->jnt_stiffness[jy];
  motor_x_ = require(model_, mjOBJ_ACTUATOR, "stylus_fx");
  motor_y_ = require(model_, mjOBJ_ACTUATOR, "stylus_fy");
  hand_x_ = require(model_, mjOBJ_ACTUATOR, "hand_fx");
  hand_y_ = require(model_, mjOBJ_ACTUATOR, "hand_fy");
  max_device_force_ = model_->actuator_ctrlrange[2 * motor_x_ + 1];
}

StylusOperator::~StylusOperator() {
  mj_deleteData(data_);
  mj_deleteModel(model_);
}

core::Twist StylusOperator::commandOf(double x, double y) const {
  return {params_.v_at_limit * x / range_x_, params_.w_at_limit * y / range_y_};
}

void StylusOperator::travelOf(const core::Twist& c, double& x, double& y) const {
  x = c.v / params_.v_at_limit * range_x_;
  y = c.w / params_.w_at_limit * range_y_;
}

void StylusOperator::reset(const core::Pose2& /*start*/, const core::Pose2& goal) {
  pilot_.reset(goal);
  mj_resetData(model_, data_);
  mj_forward(model_, data_);
  delay_line_.clear();
  stylus_ = {};
  noise_rng_ = core::Random(core::mixSeed(seed_ ^ 0x57u));
  noise_v_ = noise_w_ = 0.0;
}

core::OperatorOutput StylusOperator::act(const core::OperatorInput& in) {
  const auto& sp = params_;
  core::OperatorOutput out;
  out.user = pilot_.intent(in.pose, in.dt);
  if (!pilot_.arrived() && (sp.intent_noise_v > 0.0 || sp.intent_noise_w > 0.0)) {
    // Ornstein-Uhlenbeck: x += (e^{-dt/tau} - 1) x + sigma sqrt(1 - e^{-2 dt/tau}) N(0, 1), stationary std sigma.
    const double decay = std::exp(-dt_ / sp.intent_noise_tau);
    const double spread = std::sqrt(1.0 - decay * decay);
    noise_v_ = decay * noise_v_ + sp.intent_noise_v * spread * noise_rng_.gaussian();
    noise_w_ = decay * noise_w_ + sp.intent_noise_w * spread * noise_rng_.gaussian();
    out.user.v += noise_v_;
    out.user.w += noise_w_;
  }

  // 2. The device renders f.
  const double fx = std::isfinite(in.force.v) ? sp.force_scale * in.force.v / sp.v_at_limit : 0.0;
  const double fy = std::isfinite(in.force.w) ? sp.force_scale * in.force.w / sp.w_at_limit : 0.0;
  stylus_.device_fx = std::clamp(fx, -max_device_force_, max_device_force_);
  stylus_.device_fy = std::clamp(fy, -max_device_force_, max_device_force_);

  // 3. The hand acts on what it intended and felt reaction_delay ago.
  delay_line_.push_back({out.user, stylus_.device_fx, stylus_.device_fy});
  const auto lag = static_cast<std::size_t>(std::lround(sp.reaction_delay / dt_));
  while (delay_line_.size() > lag + 1) delay_line_.pop_front();
  const Felt& felt = delay_line_.front();
  double tx = 0.0, ty = 0.0;
  if (!pilot_.arrived()) {
    const core::Twist wanted{felt.intent.v + sp.force_gain * felt.fx / sp.force_scale * sp.v_at_limit,
                             felt.intent.w + sp.force_gain * felt.fy / sp.force_scale * sp.w_at_limit};
    travelOf(wanted, tx, ty);
    tx = std::clamp(tx, -range_x_, range_x_);
    ty = std::clamp(ty, -range_y_, range_y_);
  }
  const double x = data_->qpos[qx_], y = data_->qpos[qy_];
  stylus_.hand_fx = sp.hand_stiffness * (tx - x) - sp.hand_damping * data_->qvel[vx_] + spring_x_ * tx;
  stylus_.hand_fy = sp.hand_stiffness * (ty - y) - sp.hand_damping * data_->qvel[vy_] + spring_y_ * ty;

  // 4. One physics step (MuJoCo clips each actuator to its ctrlrange).
  data_->ctrl[motor_x_] = stylus_.device_fx;
  data_->ctrl[motor_y_] = stylus_.device_fy;
  data_->ctrl[hand_x_] = stylus_.hand_fx;
  data_->ctrl[hand_y_] = stylus_.hand_fy;
  mj_step(model_, data_);
  stylus_.x = data_->qpos[qx_];
  stylus_.y = data_->qpos[qy_];
  if (pilot_.arrived()) return out;  // the pilot has let go at the goal: no command
  out.command = commandOf(stylus_.x, stylus_.y);
  return out;
}

}  // namespace conav::sim
