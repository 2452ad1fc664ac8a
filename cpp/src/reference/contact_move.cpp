#include "surfctl/reference/contact_move.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "surfctl/model/format.hpp"
#include "surfctl/reference/path_border.hpp"

namespace surfctl {

namespace {

/// What the re-planning did, for the end of a refusal ("" when it did nothing).
std::string history(int replans, const std::vector<RouteKeepOut>& added) {
  if (replans == 0) return "";
  std::string out = " (after " + std::to_string(replans) + " re-plan" + (replans == 1 ? "" : "s") +
                    " around the arm's body, keeping the tip out of";
  for (std::size_t k = 0; k < added.size(); ++k) {
    const RouteKeepOut& ko = added[k];
    out += (k == 0 ? " " : "; ") + formatNumber(ko.radius) + " m around " + formatVector(ko.center) + " for " + ko.what;
  }
  return out + ")";
}

}  // namespace

ContactMove planContactMove(const RobotModel& model, const Scene& scene, const BeltZone& belt,
                            const Eigen::Vector2d& from, const Eigen::Vector2d& to, const Eigen::VectorXd& q0,
                            const ContactMoveOptions& o) {
  if (o.max_replans < 0) {
    throw std::invalid_argument("planContactMove: max_replans = " + std::to_string(o.max_replans) + ", expected >= 0");
  }
  if (!(o.keep_out_radius > 0.0) || !std::isfinite(o.keep_out_radius)) {
    throw std::invalid_argument("planContactMove: keep_out_radius = " + formatNumber(o.keep_out_radius) +
                                ", expected a finite value > 0");
  }
  if (!(o.keep_out_growth > 1.0) || !std::isfinite(o.keep_out_growth)) {
    throw std::invalid_argument("planContactMove: keep_out_growth = " + formatNumber(o.keep_out_growth) +
                                ", expected a finite value > 1");
  }
  SurfaceRouteOptions route_options = o.route;
  const std::size_t given = route_options.keep_outs.size();
  const auto added = [&] {
    return std::vector<RouteKeepOut>(route_options.keep_outs.begin() + static_cast<std::ptrdiff_t>(given),
                                     route_options.keep_outs.end());
  };
  const Eigen::Vector3d x_from = belt.tipCenterAt(from.x(), from.y(), belt.delta());
  const Eigen::Vector3d x_to = belt.tipCenterAt(to.x(), to.y(), belt.delta());
  // A keep-out leaves this much around either end's tip (and the margin and inflation).
  const double end_room = o.route.clearance_margin + o.route.inflation + 0.5 * o.keep_out_radius;

  for (int replans = 0;; ++replans) {
    ContactMove move;
    try {
      move.route = planSurfaceRoute(scene, belt, from, to, route_options);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("cannot be planned: ") + e.what());
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("cannot be planned: ") + e.what() + history(replans, added()));
    }
    try {
      if (const std::string why = pathBorderProblem(belt, *move.route.path); !why.empty()) {
        throw std::runtime_error(why);
      }
      move.lifted = liftPath(model, scene, belt, *move.route.path, q0, o.lifting);
      move.replans = replans;
      move.keep_outs = added();
      return move;
    } catch (const BodyClearanceError& e) {
      const std::string failed = std::string("cannot be tracked: ") + e.what();
      if (replans == o.max_replans) {
        throw std::runtime_error(failed + "; no route keeps the arm's body clear" + history(replans, added()));
      }
      const Eigen::Vector2d s = move.route.path->params(e.u());
      const Eigen::Vector3d x = belt.tipCenterAt(s.x(), s.y(), belt.delta());
      RouteKeepOut* near = nullptr;
      for (std::size_t k = given; k < route_options.keep_outs.size(); ++k) {
        RouteKeepOut& ko = route_options.keep_outs[k];
        if ((x - ko.center).norm() <= ko.radius + o.keep_out_radius && (!near || ko.radius > near->radius)) near = &ko;
      }
      if (!near) {
        route_options.keep_outs.push_back(
            {x, o.keep_out_radius, "the arm's body ('" + e.pair() + "' at (s1, s2) = " + formatVector(s) + ")"});
        near = &route_options.keep_outs.back();
      } else {
        near->radius *= o.keep_out_growth;
      }
      const double room = std::min((x_from - near->center).norm(), (x_to - near->center).norm()) - end_room;
      if (room < 0.25 * o.keep_out_radius) {
        throw std::runtime_error(failed + "; the tip is then " +
                                 formatNumber(std::min((x_from - x).norm(), (x_to - x).norm())) +
                                 " m from an end of the move, too close to route around" + history(replans, added()));
      }
      near->radius = std::min(near->radius, room);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("cannot be tracked: ") + e.what());
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("cannot be tracked: ") + e.what() + history(replans, added()));
    }
  }
}

}  // namespace surfctl
