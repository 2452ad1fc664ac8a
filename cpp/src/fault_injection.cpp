#include "surfctl/fault_injection.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace surfctl {

namespace {

std::string str(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

void nonNegative(const char* field, double v) {
  if (!std::isfinite(v) || v < 0.0)
    throw std::invalid_argument(std::string("faults.") + field + " = " + str(v) + ", expected a finite value >= 0");
}

void positive(const char* field, double v) {
  if (!std::isfinite(v) || v <= 0.0)
    throw std::invalid_argument(std::string("faults.") + field + " = " + str(v) + ", expected a finite value > 0");
}

void finite(const char* field, const Eigen::Vector3d& v) {
  if (!v.allFinite())
    throw std::invalid_argument(std::string("faults.") + field + " = [" + str(v.x()) + ", " + str(v.y()) + ", " +
                                str(v.z()) + "], expected finite values");
}

}  // namespace

bool SensorFaults::any() const {
  return q_noise_std > 0.0 || qd_noise_std > 0.0 || force_noise_std > 0.0 || force_dropout_duration > 0.0 ||
         (force_spike_interval > 0.0 && !force_spike.isZero(0.0));
}

bool PlantMismatch::any() const {
  return mass_scale != 1.0 || stiffness_scale != 1.0 || !surface_offset.isZero(0.0);
}

bool ExternalPush::any() const { return duration > 0.0 && !force.isZero(0.0); }

void FaultOptions::validate(int link_count) const {
  nonNegative("sensor.q_noise_std", sensor.q_noise_std);
  nonNegative("sensor.qd_noise_std", sensor.qd_noise_std);
  nonNegative("sensor.force_noise_std", sensor.force_noise_std);
  nonNegative("sensor.force_dropout_start", sensor.force_dropout_start);
  nonNegative("sensor.force_dropout_duration", sensor.force_dropout_duration);
  nonNegative("sensor.force_spike_start", sensor.force_spike_start);
  nonNegative("sensor.force_spike_interval", sensor.force_spike_interval);
  finite("sensor.force_spike", sensor.force_spike);
  positive("plant.mass_scale", plant.mass_scale);
  positive("plant.stiffness_scale", plant.stiffness_scale);
  finite("plant.surface_offset", plant.surface_offset);
  finite("push.force", push.force);
  finite("push.point", push.point);
  nonNegative("push.start", push.start);
  nonNegative("push.duration", push.duration);
  if (push.link < -1 || push.link >= link_count) {
    throw std::invalid_argument("faults.push.link = " + std::to_string(push.link) + ", expected -1 (the tool point) or a link index in [0, " +
                                std::to_string(link_count - 1) + "]");
  }
}

}  // namespace surfctl
