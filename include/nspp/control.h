/// @file control.h
/// Wheel-speed law of one differential-drive robot (paper §3.3, Eq. 1-5): polar
/// coordinates (rho, alpha, beta) to the next path point, a rotation mode while the
/// robot does not face the point and a forward mode once it does, wheel speeds
/// normalised to a constant speed. Plus the unicycle integrator used by tests and the
/// fleet's kinematic simulation.
///
/// Frame: x and y in pixels, angles from +x towards +y (atan2(dy, dx)). A positive
/// angular rate w = (vr - vl) / (2 l) increases the heading. That is counter-clockwise
/// when y is drawn up (the orientation convention of geom.h) and clockwise on a y-down
/// screen. alpha > 0 means the target lies on the +heading side, so the law turns with
/// vr > vl.
///
/// Two rules of the paper, taken literally, break in discrete time (docs/paper.md,
/// #forward-speed and #no-overshoot); the defaults fix them and `paper_strict` restores
/// them:
///  1. Eq. 4-5 normalise |vr| + |vl| = k, which makes the forward speed k/2. We
///     normalise to 2 * speed so the robot's forward speed is `speed_px_s`.
///  2. One tick of rotation turns (k / 2l) * dt, wider than the +-0.03 rad band the
///     robot must land in, so it flips around the band forever. We scale a tick's turn
///     down so it never exceeds |alpha|, and a tick's forward travel so it never
///     exceeds rho (the robot lands on the point instead of overshooting it).
#ifndef NSPP_CONTROL_H
#define NSPP_CONTROL_H

#include <nspp/types.h>

/// Wheel speeds of one robot, px/s (forward positive). v = (vr + vl)/2, w = (vr - vl)/(2 l).
typedef struct nspp_wheels {
    float vl, vr;
} nspp_wheels;

/// Tunables of the wheel-speed law; fill with nspp_control_def_default().
typedef struct nspp_control_def {
    float k_rho_rotate;      ///< k_rho in mode 1 (paper: 0)
    float k_alpha_rotate;    ///< k_alpha in mode 1 (paper: 1)
    float k_rho_forward;     ///< k_rho in mode 2 (paper: 1)
    float k_alpha_forward;   ///< k_alpha in mode 2 (paper: 0.01)
    float alpha_switch_rad;  ///< mode 1 while |alpha| > this, else mode 2 (paper: 0.03 rad)
    float half_axle_px;      ///< l, half the distance between the wheels, px (> 0). Default
                             ///< 20 = the paper's robot radius; the fleet uses each robot's
                             ///< radius (nspp_robot_def.half_axle_px overrides).
    float stop_px;           ///< rho below this: the point is reached, wheels 0 (default 0.01 px)
    float tick_gain;         ///< a tick turns at most this x |alpha| and drives at most this x rho
                             ///< (default 1: the no-overshoot limit, fastest with a present pose;
                             ///< <= 0.4 converges with a pose up to 3 ticks old). Not strict only;
                             ///< NSPP_CONTROL_STEER (config.h) 0 ignores it
    float alpha_drive_rad;   ///< > alpha_switch_rad: steer while driving (docs/paper.md#steer-while-driving).
                             ///< Forward mode turns by tick_gain x alpha a tick at speed x cos(alpha),
                             ///< and a robot already in it (nspp_control_steer's prev) stays in it
                             ///< up to this heading error (hysteresis). Default 0: the paper's
                             ///< forward law (k_alpha_forward). Not strict only; NSPP_CONTROL_STEER 0
                             ///< ignores it
    bool paper_strict;       ///< true: |vr| + |vl| = speed (forward speed speed/2) and no
                             ///< per-tick overshoot limit, exactly Eq. 4-5
} nspp_control_def;

/// Paper values: k_rho/k_alpha 0/1 (mode 1) and 1/0.01 (mode 2), switch 0.03 rad,
/// l = 20 px, stop 0.01 px, tick gain 1, no steering while driving (alpha_drive 0;
/// docs/paper.md#steer-while-driving measures 0.5 rad), paper_strict false.
nspp_control_def nspp_control_def_default(void);

/// Polar coordinates of a robot relative to its next point (paper Fig. 7, Eq. 1).
typedef struct nspp_polar {
    float rho;       ///< distance robot -> point, px (>= 0)
    float alpha;     ///< heading error: direction to the point minus heading, rad, in (-pi, pi]
    float beta;      ///< -heading - alpha (paper beta = pi - theta, alpha = -beta - phi), rad, in (-pi, pi]
} nspp_polar;

/// Which branch of the law produced the wheel speeds.
typedef enum nspp_control_mode {
    NSPP_CONTROL_STOP = 0,    ///< rho < stop_px: wheels 0
    NSPP_CONTROL_ROTATE = 1,  ///< paper mode 1 (|alpha| > alpha_switch_rad)
    NSPP_CONTROL_FORWARD = 2  ///< paper mode 2
} nspp_control_mode;

/// Wrap an angle to (-pi, pi], rad. Finite input only. O(1) for |a| < a few turns.
float nspp_control_wrap_angle(float a);

/// Polar coordinates (Eq. 1) of a robot at `pos` with heading `heading_rad` relative to
/// `target`. O(1).
nspp_polar nspp_control_polar(nspp_vec pos, float heading_rad, nspp_vec target);

/// The wheel-speed law (Eq. 2-5 with the mode switch of §3.3, fixes above) for one tick
/// of `dt` seconds towards `target`, at speed `speed_px_s` (the scenario's k: the
/// forward speed by default, |vr| + |vl| under paper_strict). Writes *out and returns
/// the mode. Wheel speeds satisfy |vr| + |vl| <= 2 * speed (<= speed strict); in mode 1
/// vr = -vl (turn in place), in mode 2 both are >= 0 for |alpha| <= alpha_switch_rad.
/// def, out non-NULL (NSPP_ASSERT); speed_px_s >= 0, dt > 0 (not checked: garbage in,
/// garbage out; the fleet validates its inputs). O(1).
nspp_control_mode nspp_control_wheel_speeds(const nspp_control_def *def, nspp_vec pos, float heading_rad,
                                            nspp_vec target, float speed_px_s, float dt, nspp_wheels *out);

/// nspp_control_wheel_speeds with the mode of the robot's last tick: `prev` =
/// NSPP_CONTROL_FORWARD keeps forward mode up to alpha_drive_rad (hysteresis; any other
/// value: the switch at alpha_switch_rad). With alpha_drive_rad > alpha_switch_rad (not
/// strict) forward mode steers: vr - vl turns tick_gain x alpha this tick, the forward
/// speed is speed x cos(alpha), |vr| + |vl| <= 2 speed, the tick drives at most
/// tick_gain x rho. nspp_control_wheel_speeds(...) is this with prev NSPP_CONTROL_STOP.
/// Same preconditions. O(1).
nspp_control_mode nspp_control_steer(const nspp_control_def *def, nspp_control_mode prev, nspp_vec pos,
                                     float heading_rad, nspp_vec target, float speed_px_s, float dt,
                                     nspp_wheels *out);

/// Advance a pose by dt seconds with the unicycle model (Eq. 2-3): v = (vr + vl)/2,
/// w = (vr - vl)/(2 l), integrated exactly along the arc. Heading wrapped to (-pi, pi].
/// pos, heading non-NULL; half_axle_px > 0. O(1).
void nspp_control_integrate(nspp_vec *pos, float *heading_rad, nspp_wheels w, float half_axle_px, float dt);

#endif /* NSPP_CONTROL_H */
