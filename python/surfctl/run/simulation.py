"""Running a scenario: build the C++ objects, step or run the 400 Hz loop, read the log.

    sim = surfctl.Simulation(surfctl.load_scenario("paper"))
    sim.run(progress=True)
    log = sim.log                 # numpy arrays, one row per control step
    log.to_npz("log.npz"); log.to_csv("log.csv")

The loop runs in C++ (surfctl._core.Simulation). :attr:`Simulation.log` views its
pre-allocated buffers without copying (the arrays are read-only and keep the C++
simulation alive); :meth:`Log.copy` detaches them.
"""
from __future__ import annotations

import time as _time
from typing import Any, Callable, Dict, List, Optional, Union

import numpy as np

from .. import _core
from .. import _format
from ..scenario import setup_checks
from ..scenario.build import (
    body_model_report, build_belt, build_body_model, build_lifting_options, build_model, build_options, build_params,
    build_destination, build_path, build_scene, build_surface,
)
from ..native.enums import collision_name, phase_name
from ..errors import ScenarioError
from .log import CORE_FIELDS, Log, log_arrays
from .progress import ProgressBar
from ..scenario.spec import APPROACHES, MoveSpec, Scenario, check_choices

__all__ = ["Simulation", "describe_body_model"]


def describe_body_model(report: Dict[str, Any]) -> List[str]:
    """The body model in words, for `surfctl check` and `surfctl model`: spheres and overshoot per link."""
    lines = []
    if report["warning"]:
        lines.append("WARNING: " + report["warning"] + " (robot.allow_missing_collision = true)")
    lines.append("body model: " + ("complete" if report["complete"] else "INCOMPLETE")
                 + f", {report['spheres']} spheres")
    for link in report["links"]:
        indent = "    " if link["attached_to"] else "  "
        text = f"{indent}{link['link']}: {link['spheres']} spheres ({link['source']}"
        if link["overshoot"] is not None:
            text += f", overshoot {link['overshoot'] * 1000:.1f} mm"
        if link["uncovered"] is not None:
            text += f", geometry up to {link['uncovered'] * 1000:.1f} mm outside the spheres"
        text += ")"
        if link["attached_to"]:
            text += f"; off the chain, carried by {link['attached_to']}"
            if link["passive_joints"]:
                text += " with " + ", ".join(f"{j} = {_format.number(v)}" for j, v in link["passive_joints"].items())
        if link["unusable"]:
            text += "; cannot use " + ", ".join(link["unusable"])
        if link["missing"]:
            text += "  <- NOT MODELLED"
        lines.append(text)
    return lines


class Simulation:
    """A scenario made runnable: the robot, scene, belt zone, targets, reference and the C++ loop.

    Construction does the set-up work (inverse kinematics of the start and the target,
    the lifted path) and raises :class:`ScenarioError` (a ValueError naming the field) when
    the scenario cannot be realized. Attributes: scenario, model, surface, scene, belt,
    params, options, plan, q0, q_target, target (SurfaceIkResult), start (SurfaceIkResult or
    None when start_joints was given), path (SurfacePath or None), lifted (LiftedPath or
    None), setup_time (s).
    """

    def __init__(self, scenario: Scenario):
        t0 = _time.perf_counter()
        s = scenario
        check_choices(s)
        self.scenario = s
        self.model = build_model(s)
        self.surface = build_surface(s.surface)
        self.body = build_body_model(s, self.model)
        #: the body model as summary.json shows it (docs/geometry.md, "The body model")
        self.body_report = body_model_report(self.body, s.robot.allow_missing_collision)
        self.scene = build_scene(s, self.model, self.surface, self.body)
        try:
            self.scene.validate(self.model)
        except ValueError as exc:
            raise ScenarioError("robot", f"the scene does not fit the robot: {exc}", s.source) from None
        try:
            self.belt = build_belt(s, self.surface)
        except ValueError as exc:
            raise ScenarioError("task.delta", f"got {_format.number(s.task.delta)}: {exc}", s.source) from None
        self.params = build_params(s)
        self.options = build_options(s, self.model)
        setup_checks.check_scene_setup(self)  # bad input the load cannot see (docs/bad-input.md)

        # Start configuration: given, or by IK of the start tool point with the tool pointing
        # at the surface (the paper's start Euler angles use an unstated convention).
        self.start = None
        if s.task.start_joints is not None:
            self.q0 = np.array(s.task.start_joints, dtype=float)
        else:
            p = np.array(s.task.start_tool_position, dtype=float)
            axis = -np.asarray(self.surface.project(p).normal)
            try:
                self.start = _core.solve_tool_target(self.model, self.scene, p, axis)
            except (RuntimeError, ValueError) as exc:
                raise ScenarioError("task.start_tool_position", f"got {_format.vector(p)}: no feasible start "
                                    f"configuration: {exc}", s.source) from None
            self.q0 = np.array(self.start.q)

        try:
            self.target = _core.solve_surface_target(self.model, self.scene, self.belt, np.array(s.task.target),
                                                     seed=self.q0)
        except (RuntimeError, ValueError) as exc:
            raise ScenarioError("task.target", f"got {_format.vector(s.task.target)}: no feasible target "
                                f"configuration: {exc}", s.source) from None
        self.q_target = np.array(self.target.q)
        setup_checks.check_reference_setup(self)
        # The nearest approach's landing and the moves in contact; the path starts where they end.
        self.landing = None
        self.moves: List[Dict[str, Any]] = []
        end_params, end_q = self._plan_moves()
        if self.landing is not None:
            self.q_target = np.array(self.landing.q)

        self.path = None
        self.lifted = None
        if s.task.path.type != "none":
            try:
                self.path = build_path(s, np.asarray(self.target.params))
                why = _core.path_border_problem(self.belt, self.path)
                if why:
                    raise ValueError(why)
                # A path that starts elsewhere is reached by a lead-in: the destination merges onto it.
                destination = build_destination(s, self.path, end_params)
                setup_checks.check_lead_in_laps(s, self.path, destination, end_params)
                if destination is not self.path:
                    why = _core.path_border_problem(self.belt, destination)
                    if why:
                        raise ValueError(f"its lead-in: {why}")
                # From the target, the lifting may start from another of its IK candidates or a 2π-
                # equivalent (chooseLiftStart, docs/reference.md); after a landing or moves it continues
                # where they end.
                from_target = self.landing is None and not self.moves
                starts = _core.lift_start_candidates(self.target) if from_target else [end_q]
                chosen = _core.choose_lift_start(self.model, self.scene, self.belt, destination, starts, self.q0,
                                                 build_lifting_options(s),
                                                 _core.LiftStartOptions(windings=from_target))
                if from_target:
                    self.q_target = np.array(chosen.q0)
                self.lifted = chosen.lifted
            except ScenarioError:
                raise
            except (RuntimeError, ValueError) as exc:
                raise ScenarioError("task.path", f"the path cannot be tracked: {exc}", s.source) from None

        # The soft touch-down: hover above the first contact target (the landing of a nearest approach).
        self.hover = None
        self.hover_problem = ""
        if s.task.touchdown == "above":
            self.hover_problem = _core.hover_start_problem(self.model, self.belt, self.q0)
            try:
                if not self.hover_problem:
                    # The contact configuration the task uses (the lift's start may be another winding).
                    self.hover = _core.solve_hover_above(self.model, self.scene, self.belt,
                                                         self.landing if self.landing is not None else self.target,
                                                         q=self.q_target)
            except (RuntimeError, ValueError) as exc:
                self.hover_problem = str(exc)
        self.plan = _core.TaskPlan(q_target=self.q_target, approach_timeout=s.task.approach_timeout,
                                   stabilize_duration=s.task.stabilize_duration, track_settle=s.task.track_settle,
                                   path_laps=s.task.path.laps)
        if self.hover is not None:
            self.plan.q_above = np.array(self.hover.q)
        self.plan.moves = [_core.TaskMove(m["lifted"].trajectory, m["route"].path, m["hold"]) for m in self.moves]
        if self.lifted is not None:
            self.plan.path = self.lifted.trajectory
            self.plan.surface_path = self.path  # the task-space target of Track
            if self.lifted.time_scaling == _core.TimeScaling.RATE_AWARE:
                self.plan.path_parameter = self.lifted.u_samples
            setup_checks.check_laps_run_length(s, self.lifted.trajectory.duration)
        try:
            self._sim = _core.Simulation(self.model, self.scene, self.belt, self.plan, self.params, self.options,
                                         self.q0)
        except ValueError as exc:
            raise ScenarioError("scenario", str(exc), s.source) from None
        self.setup_time = _time.perf_counter() - t0
        self.wall_time = 0.0
        self._pair_names: Optional[List[str]] = None

    def _plan_moves(self):
        """task.approach = "nearest" and [[task.moves]] (docs/navigation.md §4.2), as the C++ planMoves: the
        landing, then every move planned around the regions and lifted from where the last one ended.
        Returns the (s1, s2) and configuration the path starts from."""
        s = self.scenario
        if s.task.approach not in APPROACHES:  # a spec changed in code has not been through the reader
            raise ScenarioError("task.approach", f"got {_format.value(s.task.approach)}, expected one of "
                                f"{_format.choices(APPROACHES)}", s.source)
        end_params, end_q = np.asarray(self.target.params), self.q_target
        legs = []
        if s.task.approach == "nearest":
            p = np.asarray(self.surface.project(np.asarray(self.model.forward_kinematics(self.q0))[:3, 3]).point)
            where = f'got "nearest": the surface point nearest the start, {_format.vector(p)}'
            why = self.belt.border_problem(p)
            if why:
                raise ScenarioError("task.approach", f"{where}: {why}", s.source)
            try:
                self.landing = _core.solve_surface_target(self.model, self.scene, self.belt, p, seed=self.q0)
            except (RuntimeError, ValueError) as exc:
                raise ScenarioError("task.approach", f"{where}, has no feasible configuration: {exc}",
                                    s.source) from None
            end_params, end_q = np.asarray(self.landing.params), np.array(self.landing.q)
            if np.linalg.norm(np.asarray(self.target.params) - end_params) > 1e-9:
                legs.append(("task.approach", MoveSpec(to_s1s2=tuple(self.target.params),
                                                       hold=s.task.stabilize_duration)))
        legs += [(f"task.moves[{i}]", m) for i, m in enumerate(s.task.moves)]
        for field_name, move in legs:
            to = np.asarray(move.to_s1s2, dtype=float)
            what = f"the move from {_format.vector(end_params)} to {_format.vector(to)} "
            options = _core.ContactMoveOptions(
                route=_core.SurfaceRouteOptions(clearance_margin=move.clearance_margin),
                lifting=_core.PathLiftingOptions(alpha=move.alpha, clearance_margin=move.clearance_margin,
                                                 sample_period=s.plant.period))
            try:
                planned = _core.plan_contact_move(self.model, self.scene, self.belt, end_params, to, end_q, options)
            except (RuntimeError, ValueError) as exc:
                raise ScenarioError(field_name, f"{what}{exc}", s.source) from None
            route, lifted = planned.route, planned.lifted
            self.moves.append({"field": field_name, "from": end_params, "to": to, "route": route, "lifted": lifted,
                               "hold": move.hold, "replans": planned.replans, "keep_outs": planned.keep_outs})
            end_params, end_q = to, np.array(lifted.trajectory.q)[-1]
        return end_params, end_q

    # ------------------------------------------------------------------ stepping
    def step(self) -> bool:
        """One control period; False once the run is over (finished or stopped)."""
        t = _time.perf_counter()
        more = self._sim.step()
        self.wall_time += _time.perf_counter() - t
        return more

    def run(self, progress: Union[bool, Callable[[int, int], None], None] = False) -> "Log":
        """Step until the task is done, a fatal event stops it, or the log is full.

        ``progress=True`` prints a text progress bar to stderr on runs longer than a second;
        a callable gets (step, capacity) every 400 steps. Returns the log.
        """
        bar = ProgressBar() if progress is True else None
        cb = bar if bar is not None else (progress if callable(progress) else None)
        t = _time.perf_counter()
        try:
            self._sim.run(cb)
        finally:
            self.wall_time += _time.perf_counter() - t
            if bar is not None:
                bar.close(self._sim.log_size)
        return self.log

    # ------------------------------------------------------------------ state
    @property
    def core(self) -> _core.Simulation:
        """The C++ simulation."""
        return self._sim

    @property
    def finished(self) -> bool:
        return self._sim.finished

    @property
    def stopped(self) -> bool:
        return self._sim.stopped

    @property
    def stop_reason(self) -> str:
        return self._sim.stop_reason

    @property
    def contact_step(self) -> Optional[int]:
        return self._sim.contact_step

    @property
    def mode_switch_step(self) -> Optional[int]:
        return self._sim.mode_switch_step

    @property
    def steps(self) -> int:
        return self._sim.log_size

    @property
    def capacity(self) -> int:
        return self._sim.log_capacity

    @property
    def pair_names(self) -> List[str]:
        if self._pair_names is None:
            self._pair_names = [self._sim.clearance_pair_name(i) for i in range(self._sim.clearance_pair_count)]
        return self._pair_names

    @property
    def events(self) -> List[Dict[str, Any]]:
        """Events as dicts: type (label), step, time, index, value, fatal, and a description."""
        period = self.scenario.plant.period
        out = []
        for e in self._sim.events:
            d = {"type": e.name, "step": e.step, "time": e.step * period, "index": e.index, "value": e.value,
                 "fatal": e.fatal}
            d["description"] = self._describe(e)
            out.append(d)
        return out

    def _describe(self, e) -> str:
        T = _core.SimEventType
        names = [j.name for j in self.model.joints]
        if e.type == T.PHASE_CHANGE:
            return f"phase -> {phase_name(e.index)}"
        if e.type in (T.VELOCITY_LIMIT, T.JOINT_LIMIT) and 0 <= e.index < len(names):
            return f"joint {names[e.index]}"
        if e.type == T.CLEARANCE_VIOLATION and 0 <= e.index < self._sim.clearance_pair_count:
            return self._sim.clearance_pair_name(e.index)
        if e.type == T.CONTROLLER_FAULT:
            try:
                return _core.ControlStatus(e.index).description
            except ValueError:
                return str(e.index)
        if e.type == T.SATURATION:
            joints = [names[i] for i in range(len(names)) if (e.index >> i) & 1]
            return "saturated: " + (", ".join(joints) if joints else "none")
        if e.type == T.FORCE_UNREACHABLE:
            reason = _core.DepthLimit(e.index).description
            return f"force unreachable: needs ≈ {e.value:.3g} m depth, limit {e.bound:.3g} m ({reason})"
        if e.type == T.APPROACH_STALLED:
            return (f"approach stalled: V = {e.value:.4g} has not fallen by 0.1 % for 2 s, the tool "
                    f"{e.bound:.3g} m from the destination (a local minimum of the navigation function, "
                    f"or a saddle the dynamics hold)")
        if e.type == T.HOVER_ABANDONED:
            return (f"hover point given up {e.value:.3g} m away (V held still for 1 s with the hover barrier): "
                    f"the tool touches down directly")
        if e.type == T.COLLISION:
            parts = self._sim.collision_description(e)
            return collision_name(e.index) + (f": {parts}" if parts else "")
        return ""

    @property
    def log(self) -> Log:
        """The log so far: read-only numpy views of the C++ buffers (no copy), plus metadata."""
        sim = self._sim
        n = self.model.dof
        arrays = log_arrays({name: sim.log_array(name) for name in CORE_FIELDS}, n, self.options.log_every)
        lower, upper = self.model.position_limits
        s = self.scenario
        meta = {
            "scenario": s.name, "period": s.plant.period, "dof": n, "joint_names": [j.name for j in self.model.joints],
            "pair_names": self.pair_names, "velocity_limits": np.asarray(self.model.velocity_limits).tolist(),
            "position_lower": np.asarray(lower).tolist(), "position_upper": np.asarray(upper).tolist(),
            "events": self.events, "contact_step": self.contact_step, "mode_switch_step": self.mode_switch_step,
            "finished": self.finished, "stopped": self.stopped, "stop_reason": self.stop_reason,
            "dropped_events": int(self._sim.dropped_events), "moves": len(self.moves), "max_force": s.max_force,
            "touchdown": self.touchdown_description(),
            "wall_time": self.wall_time, "setup_time": self.setup_time, "desired_force": s.task.desired_force,
            "delta": s.task.delta, "eps_d": s.eps_d, "stiffness": s.surface.stiffness,
            "plant": s.plant.type, "controller": s.controller.type, "nav_form": s.controller.nav_form,
            "cross_term": s.controller.cross_term, "capacity": self.capacity,
            "q0": self.q0.tolist(), "q_target": self.q_target.tolist(),
            "path_duration": float(self.lifted.duration) if self.lifted is not None else None,
            "body_model": self.body_report,
            "scenario_spec": s.to_dict(),  # the whole resolved scenario: a saved log can be replayed
        }
        return Log(arrays, meta)

    def touchdown_description(self) -> str:
        """How the tool touches down: from a hover point above the target, or where it meets the belt."""
        if self.hover is not None:
            return (f"above: from a hover point {_format.number(_core.hover_gap(self.belt), 4)} m above the "
                    f"first contact target")
        if self.scenario.task.touchdown == "above":
            return f"direct: no feasible hover configuration ({self.hover_problem})"
        return "direct: where the approach meets the belt (task.touchdown = \"direct\")"

    def describe_setup(self) -> str:
        """What the set-up resolved: start, target, margins, the path (for `surfctl check`)."""
        s = self.scenario
        num = _format.number
        np_fmt = dict(precision=4, suppress_small=True, max_line_width=200)
        lines = [f"scenario {s.name!r}" + (f" ({s.source})" if s.source else ""),
                 f"robot: {self.model.name}, {self.model.dof} joints, base at {list(s.robot.base_position)}, "
                 f"{len(self.scene.body_spheres)} body spheres"]
        lines += describe_body_model(self.body_report)
        lines += [f"surface: {s.surface.type}, K_e = {num(s.surface.stiffness)} N/m, F_d = "
                  f"{num(s.task.desired_force)} N, eps_d = {num(s.eps_d)} m, delta = {num(s.task.delta)} m, "
                  f"rho_m = {num(self.surface.min_radius_of_curvature(), 4)} m",
                  f"obstacles: {len(s.obstacles)}, surface regions: {len(s.regions)}"]
        fk0 = np.asarray(self.model.forward_kinematics(self.q0))[:3, 3]
        lines.append(f"start q0 [rad]: {np.array2string(self.q0, **np_fmt)}")
        lines.append(f"  tool point: {np.array2string(fk0, **np_fmt)} m")
        if self.start is not None:
            lines.append(f"  joint margin {self.start.min_joint_margin:.3f} rad, clearance "
                         f"{self.start.min_clearance:.3f} m ({self.start.min_clearance_pair})")
        t = self.target
        lines.append(f"target q_d [rad]: {np.array2string(self.q_target, **np_fmt)}")
        lines.append(f"  (s1, s2) = {np.array2string(np.asarray(t.params), **np_fmt)}, tip centre "
                     f"{np.array2string(np.asarray(t.tip_target), **np_fmt)} m")
        lines.append(f"  joint margin {t.min_joint_margin:.3f} rad, clearance {t.min_clearance:.3f} m "
                     f"({t.min_clearance_pair}), position error {t.position_error:.2e} m")
        lines.append(f"touch-down: {self.touchdown_description()}")
        if self.landing is not None:
            where = np.array2string(np.asarray(self.landing.params), **np_fmt)
            lines.append(f"landing (approach = nearest): (s1, s2) = {where}")
        for m in self.moves:
            L = m["lifted"]
            lines.append(f"{m['field']}: move to (s1, s2) = {np.array2string(m['to'], **np_fmt)}, "
                         f"{len(m['route'].path.waypoints)} waypoints, {L.duration:.2f} s + {m['hold']:.2f} s hold, "
                         f"tip clearance {m['route'].min_clearance:.3f} m ({m['route'].min_clearance_what}), body "
                         f"clearance {L.min_clearance:.3f} m ({L.min_clearance_pair})")
        if self.lifted is not None:
            L = self.lifted
            lines.append(f"path: {self.path.describe()}")
            lines.append(f"  duration {L.duration:.2f} s, max |qd_d|/u_max {L.max_velocity_ratio:.3f}, joint margin "
                         f"{L.min_joint_margin:.3f} rad, clearance {L.min_clearance:.3f} m ({L.min_clearance_pair})")
        else:
            lines.append("path: none (point stabilization only)")
        lines.append(f"controller: {s.controller.type} (nav_form {s.controller.nav_form}, cross_term "
                     f"{s.controller.cross_term}), plant: {s.plant.type}, period {num(s.plant.period)} s")
        lines.append(f"run: up to {self.capacity} steps ({self.capacity * s.plant.period:.2f} s)")
        return "\n".join(lines)
