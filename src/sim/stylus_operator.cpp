#include "conav/sim/stylus_operator.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "conav/core/obstacles.hpp"

namespace conav::sim {

namespace {

int require(const mjModel* m, mjtObj type, const char* name) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) throw MujocoError(std::string("stylus model: no ") + mju_type2Str(type) + " '" + name + "'");
  return id;
}

}  // namespace

core::Vec2 StylusOperator::obstacleCentre(std::size_t i, double t) const {
  return motions_.empty() ? obstacles_[i].center : core::obstacleCentreAt(obstacles_[i].center, motions_[i], t);
}

StylusOperator::StylusOperator(const core::StylusParams& stylus, const core::PilotParams& pilot, double dt,
                               std::uint64_t seed, const std::string& models_dir, std::vector<core::Circle> obstacles,
                               std::vector<core::ObstacleMotion> motions)
    : params_(core::resolveOperatorPreset(stylus)),
      dt_(dt),
      pilot_(pilot),
      seed_(seed),
      noise_rng_(seed),
      pilot_params_(pilot),
      obstacles_(std::move(obstacles)),
      model_rng_(seed),
      clock_(params_.intermittent_min, params_.intermittent_max, dt),
      adversary_(params_.adversary_rate, params_.adversary_duration, dt),
      motions_(std::move(motions)) {
  if (!motions_.empty() && motions_.size() != obstacles_.size())
    throw std::invalid_argument("StylusOperator: " + std::to_string(motions_.size()) + " motions for " +
                                std::to_string(obstacles_.size()) + " obstacles: give one per obstacle or none");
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
  // The trial's person: its reaction time and grip drawn from the seed, then the clocks from the start.
  model_rng_ = core::Random(core::mixSeed(seed_ ^ 0x4f50u));
  reaction_time_ = drawReactionTime(model_rng_, params_);
  impedance_ = drawImpedance(model_rng_, params_);
  clock_.reset();
  adversary_.reset();
  adversary_target_ = -1;
  aim_x_ = aim_y_ = 0.0;
}

void StylusOperator::onEvent() { reaction_time_ = drawReactionTime(model_rng_, params_); }

core::Twist StylusOperator::intentOf(const core::OperatorInput& in) {
  const auto& sp = params_;
  core::Twist user = pilot_.intent(in.pose, in.dt);
  if (pilot_.arrived()) return user;
  if (sp.intent_noise_v > 0.0 || sp.intent_noise_w > 0.0) {
    // Ornstein-Uhlenbeck: x += (e^{-dt/tau} - 1) x + sigma sqrt(1 - e^{-2 dt/tau}) N(0, 1), stationary std sigma.
    const double decay = std::exp(-dt_ / sp.intent_noise_tau);
    const double spread = std::sqrt(1.0 - decay * decay);
    noise_v_ = decay * noise_v_ + sp.intent_noise_v * spread * noise_rng_.gaussian();
    noise_w_ = decay * noise_w_ + sp.intent_noise_w * spread * noise_rng_.gaussian();
    user.v += noise_v_;
    user.w += noise_w_;
  }
  if (sp.adversary_rate > 0.0 && !obstacles_.empty()) {
    // An excursion is an event: the hand's reaction time is drawn anew, its target the obstacle nearest now,
    // followed where it moves.
    if (adversary_.tick(model_rng_)) {
      onEvent();
      if (motions_.empty()) {
        adversary_target_ = core::nearestObstacle(in.pose.position(), obstacles_).index;
      } else {
        core::obstaclesAt(obstacles_, motions_, in.t, obstacles_now_);
        adversary_target_ = core::nearestObstacle(in.pose.position(), obstacles_now_).index;
      }
    }
    if (adversary_.active() && adversary_target_ >= 0)
      user = headFor(in.pose, obstacleCentre(static_cast<std::size_t>(adversary_target_), in.t), pilot_params_);
  }
  return user;
}

void StylusOperator::aimAt(const Felt& felt) {
  const auto& sp = params_;
  if (!clock_.tick(model_rng_)) return;  // intermittent control: the aim is held between re-plans
  const double gain = felt.adversarial ? 0.0 : sp.force_gain;
  core::Twist wanted{felt.intent.v + gain * felt.fx / sp.force_scale * sp.v_at_limit,
                     felt.intent.w + gain * felt.fy / sp.force_scale * sp.w_at_limit};
  wanted.v = signalDependentNoise(model_rng_, wanted.v, sp.motor_noise);
  wanted.w = signalDependentNoise(model_rng_, wanted.w, sp.motor_noise);
  travelOf(wanted, aim_x_, aim_y_);
  aim_x_ = std::clamp(aim_x_, -range_x_, range_x_);
  aim_y_ = std::clamp(aim_y_, -range_y_, range_y_);
}

core::OperatorOutput StylusOperator::act(const core::OperatorInput& in) {
  const auto& sp = params_;
  core::OperatorOutput out;
  out.user = intentOf(in);

  // 2. The device renders f.
  const double fx = std::isfinite(in.force.v) ? sp.force_scale * in.force.v / sp.v_at_limit : 0.0;
  const double fy = std::isfinite(in.force.w) ? sp.force_scale * in.force.w / sp.w_at_limit : 0.0;
  stylus_.device_fx = std::clamp(fx, -max_device_force_, max_device_force_);
  stylus_.device_fy = std::clamp(fy, -max_device_force_, max_device_force_);

  // 3. The hand acts on what it intended and felt its reaction time ago.
  delay_line_.push_back({out.user, stylus_.device_fx, stylus_.device_fy, adversary_.active()});
  const auto lag = static_cast<std::size_t>(std::lround(reaction_time_ / dt_));
  while (delay_line_.size() > lag + 1) delay_line_.pop_front();
  double tx = 0.0, ty = 0.0;
  if (!pilot_.arrived()) {
    aimAt(delay_line_.front());
    tx = aim_x_;
    ty = aim_y_;
  }
  const double x = data_->qpos[qx_], y = data_->qpos[qy_];
  stylus_.hand_fx = impedance_.stiffness * (tx - x) - impedance_.damping * data_->qvel[vx_] + spring_x_ * tx;
  stylus_.hand_fy = impedance_.stiffness * (ty - y) - impedance_.damping * data_->qvel[vy_] + spring_y_ * ty;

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
