//! The right-hand side of (9) and every output the FMU reads, written once more over a
//! generic scalar so that forward-mode automatic differentiation gives exact derivatives:
//! evaluated with `f64` it is the model (equal to [`WingBody::terms`] and
//! [`WingBody::solve_free`] to rounding, tests/tangent.rs), evaluated with the dual numbers
//! of the `num-dual` crate it carries one directional derivative along with every value.
//!
//! Why a second, scalar form: the fast path is written for `f64` lanes (`wide::f64x2`) and
//! precomputes pose-only terms; making it generic would slow the trim for nothing. This
//! form is the per-point Lagrangian sum of docs/model.md §5 (the form the fast path is
//! tested against), with no caches.

use std::f64::consts::TAU;

use num_dual::DualNum;

use crate::clamped::Mount;
use crate::dynamics::WingBody;

/// A real scalar: `f64`, or a dual number over `f64`.
pub trait Real: DualNum<Primitive = f64> + Copy {}
impl<T: DualNum<Primitive = f64> + Copy> Real for T {}

/// A 3-vector of scalars `D` (in B or in G).
#[derive(Debug, Clone, Copy)]
struct V<D>([D; 3]);

impl<D: Real> V<D> {
    fn new(x: D, y: D, z: D) -> Self {
        V([x, y, z])
    }
    fn zero() -> Self {
        let z = D::from(0.0);
        V([z, z, z])
    }
    fn add(self, o: Self) -> Self {
        V([self.0[0] + o.0[0], self.0[1] + o.0[1], self.0[2] + o.0[2]])
    }
    fn sub(self, o: Self) -> Self {
        V([self.0[0] - o.0[0], self.0[1] - o.0[1], self.0[2] - o.0[2]])
    }
    fn scale(self, k: D) -> Self {
        V([self.0[0] * k, self.0[1] * k, self.0[2] * k])
    }
    fn dot(self, o: Self) -> D {
        self.0[0] * o.0[0] + self.0[1] * o.0[1] + self.0[2] * o.0[2]
    }
    /// R(θ) v, with (s, c) = (sin θ, cos θ).
    fn rotate(self, (s, c): (D, D)) -> Self {
        let [x, y, z] = self.0;
        V([c * x - s * z, y, s * x + c * z])
    }
    /// R'(θ) v.
    fn rotate_rate(self, (s, c): (D, D)) -> Self {
        let [x, _, z] = self.0;
        V([-(s * x) - c * z, D::from(0.0), c * x - s * z])
    }
}

/// Everything the right-hand side reads that a host can move, in scalars `D`.
#[derive(Debug, Clone, Copy)]
pub struct Knowns<D> {
    /// The wing command [f (Hz), Θ_p, Θ_o (rad), ξ, Σ (rad)].
    pub command: [D; 5],
    /// The disturbance [W_X, W_Z (m/s), F_X, F_Z (N), M (N m)].
    pub disturbance: [D; 5],
    /// The flight state [X, Z, θ_b, Ẋ, Ż, θ̇_b, ψ, ∫P⁺dt] (SI).
    pub state: [D; 8],
}

/// The load on one blade element of the left wing, in scalars `D`.
#[derive(Debug, Clone, Copy)]
pub struct ElementTangent<D> {
    /// X component of its force in G, N.
    pub force_x: D,
    /// Z component of its force in G, N.
    pub force_z: D,
    /// Effective angle of attack α, rad.
    pub alpha: D,
}

/// The right-hand side and the outputs at one instant, in scalars `D`.
#[derive(Debug, Clone)]
pub struct Evaluation<D> {
    /// Time derivative of the flight state [Ẋ, Ż, θ̇, Ẍ, Z̈, θ̈, ψ̇, P⁺].
    pub derivative: [D; 8],
    /// Aerodynamic force of both wings and the body drag in G, [X, Z], N.
    pub aero_force: [D; 2],
    /// Flapping joint torque of both wings, N m.
    pub flap_torque: D,
    /// Wing power P_tot, W.
    pub power: D,
    /// Fold-hinge power, W.
    pub fold_power: D,
    /// Root flap, root pitch and fold angles (φ_r, θ_r, σ), rad.
    pub angles: [D; 3],
    /// Every element of the left wing, root to tip.
    pub elements: Vec<ElementTangent<D>>,
}

/// The prescribed pose: angles, rates and φ̈ (rad, rad/s, rad/s²).
struct Pose<D> {
    flap: D,
    flap_rate: D,
    flap_accel: D,
    pitch: D,
    fold: D,
    fold_rate: D,
    twist: D,
}

/// The kinematics (1)–(4) at the knowns' phase.
fn pose<D: Real>(model: &WingBody, k: &Knowns<D>) -> Pose<D> {
    let p = model.params();
    let [f, pitch_phase, pitch_offset, twist, fold_amp] = k.command;
    let rate = f * TAU;
    let (s, c) = k.state[6].sin_cos();
    let (sp, _) = (k.state[6] + pitch_phase).sin_cos();
    let half = fold_amp * 0.5;
    Pose {
        flap: c * (-p.flap_amplitude),
        flap_rate: s * p.flap_amplitude * rate,
        flap_accel: c * p.flap_amplitude * rate * rate,
        pitch: sp * (-p.pitch_amplitude) + pitch_offset,
        fold: half - half * s,
        fold_rate: -(half * c * rate),
        twist,
    }
}

/// Span direction (0, cos a, −sin a) in B and its derivative.
fn span<D: Real>(angle: D) -> (V<D>, V<D>) {
    let (s, c) = angle.sin_cos();
    let z = D::from(0.0);
    (V::new(z, c, -s), V::new(z, -s, -c))
}

/// The sums of (9) over the elements and the point masses.
struct Sums<D> {
    mass: [[D; 4]; 4],
    bias: [D; 4],
    aero: [D; 4],
    fold_moment: D,
}

/// The blade elements and point masses of both wings at body pitch (s, c), pitch rate
/// `w` and air-relative body velocity `air` (G).
fn sums<D: Real>(
    model: &WingBody,
    pose: &Pose<D>,
    (sc, w): ((D, D), D),
    air: V<D>,
    elements: &mut Vec<ElementTangent<D>>,
) -> Sums<D> {
    let p = model.params();
    let n = p.segments;
    let armwing = p.armwing_segments();
    let konst = crate::aero::ElementConstants::new(p);
    let zero = D::from(0.0);
    let shoulder = V::new(D::from(p.shoulder_x), zero, D::from(p.shoulder_z));
    let (span_arm, dspan_arm) = span(pose.flap);
    let (span_hand, dspan_hand) = span(pose.flap + pose.fold);
    let wrist = 0.5 * p.semispan();
    let mw = 2.0 * p.point_mass();
    let mut s = Sums {
        mass: [[zero; 4]; 4],
        bias: [zero, D::from(p.body_mass() * p.gravity), zero, zero],
        aero: [zero; 4],
        fold_moment: zero,
    };
    s.mass[0][0] = D::from(p.body_mass());
    s.mass[1][1] = D::from(p.body_mass());
    s.mass[2][2] = D::from(p.body_pitch_inertia);
    for i in 0..n {
        let r = p.station(i);
        let hand = i >= armwing;
        let (sp, pos, dflap, dfold) = if hand {
            let out = r - wrist;
            let pos = shoulder
                .add(span_arm.scale(D::from(wrist)))
                .add(span_hand.scale(D::from(out)));
            let dfold = dspan_hand.scale(D::from(out));
            (
                span_hand,
                pos,
                dspan_arm.scale(D::from(wrist)).add(dfold),
                dfold,
            )
        } else {
            let pos = shoulder.add(span_arm.scale(D::from(r)));
            (span_arm, pos, dspan_arm.scale(D::from(r)), V::zero())
        };
        let col_pitch = pos.rotate_rate(sc);
        let col_flap = dflap.rotate(sc);
        let col_fold = dfold.rotate(sc);
        let v = air
            .add(col_pitch.scale(w))
            .add(col_flap.scale(pose.flap_rate))
            .add(col_fold.scale(pose.fold_rate));
        let factor = if n > 1 {
            (pose.twist - 1.0) * (i as f64 / (n - 1) as f64) + 1.0
        } else {
            D::from(1.0)
        };
        let (st, ct) = (pose.pitch * factor).sin_cos();
        let normal0 = V::new(zero, -sp.0[2], sp.0[1]);
        let chord = V::new(ct, zero, zero).add(normal0.scale(st)).rotate(sc);
        let normal = normal0.scale(ct).sub(V::new(st, zero, zero)).rotate(sc);
        let (a, b) = (-v.dot(normal), v.dot(chord));
        let (fc, fnn) = components(&konst, a, b);
        let f = chord.scale(fc).add(normal.scale(fnn));
        elements.push(ElementTangent {
            force_x: f.0[0],
            force_z: f.0[2],
            alpha: a.atan2(b),
        });
        s.aero[0] += f.0[0] * 2.0;
        s.aero[1] += f.0[2] * 2.0;
        s.aero[2] += f.dot(col_pitch) * 2.0;
        s.aero[3] += f.dot(col_flap) * 2.0;
        s.fold_moment += f.dot(col_fold) * 2.0;
        if !hand {
            point_mass(
                &mut s,
                mw,
                p.gravity,
                [col_pitch, col_flap],
                (pos, dflap, span_arm.scale(D::from(r))),
                (sc, w, pose.flap_rate),
            );
        }
    }
    s
}

/// Adds one armwing point mass (both wings, `mw` kg) to the mass matrix and the bias.
fn point_mass<D: Real>(
    s: &mut Sums<D>,
    mw: f64,
    g: f64,
    [col_pitch, col_flap]: [V<D>; 2],
    (pos, dflap, radial): (V<D>, V<D>, V<D>),
    (sc, w, flap_rate): ((D, D), D, D),
) {
    let (zero, one) = (D::from(0.0), D::from(1.0));
    let cols = [
        V::new(one, zero, zero),
        V::new(zero, zero, one),
        col_pitch,
        col_flap,
    ];
    for (row, ca) in s.mass.iter_mut().zip(&cols) {
        for (m, cb) in row.iter_mut().zip(&cols) {
            *m += ca.dot(*cb) * mw;
        }
    }
    let pg = pos.rotate(sc);
    let bias = V::new(-pg.0[0], zero, -pg.0[2])
        .scale(w * w)
        .add(dflap.rotate_rate(sc).scale(w * flap_rate * 2.0))
        .sub(radial.rotate(sc).scale(flap_rate * flap_rate));
    for (b, ca) in s.bias.iter_mut().zip(&cols) {
        *b += (ca.dot(bias) + ca.0[2] * g) * mw;
    }
}

/// [`crate::aero::ElementConstants::components`] over `D`: (F·ĉ, F·n̂), N.
fn components<D: Real>(k: &crate::aero::ElementConstants, a: D, b: D) -> (D, D) {
    let u2 = a * a + b * b;
    let lift_u2 = a * b * (k.lift * 2.0);
    let drag_u2 = u2 * k.drag_0 - (b * b - a * a) * k.drag_2;
    let scale = (u2 + f64::MIN_POSITIVE).sqrt().recip() * k.half_rho_area;
    (
        scale * (lift_u2 * a - drag_u2 * b),
        scale * (lift_u2 * b + drag_u2 * a),
    )
}

/// The right-hand side and the outputs of `model` at the knowns `k`, with the body held on
/// `held` when given (the clamped mode: the body at the mount, no body acceleration) and
/// free otherwise.
pub fn evaluate<D: Real>(model: &WingBody, held: Option<&Mount>, k: &Knowns<D>) -> Evaluation<D> {
    let p = model.params();
    let pose = pose(model, k);
    let body = match held {
        None => [k.state[2], k.state[3], k.state[4], k.state[5]],
        Some(m) => [
            D::from(m.pitch),
            D::from(m.wind_speed),
            D::from(0.0),
            D::from(0.0),
        ],
    };
    let [pitch, vx, vz, w] = body;
    let sc = pitch.sin_cos();
    let [gx, gz, fx, fz, moment] = k.disturbance;
    let (ux, uz) = (vx - gx, vz - gz);
    let zero = D::from(0.0);
    let mut elements = Vec::with_capacity(p.segments);
    let mut s = sums(model, &pose, (sc, w), V::new(ux, zero, uz), &mut elements);
    if p.body_drag_area > 0.0 {
        let kd = (ux * ux + uz * uz).sqrt() * (0.5 * p.air_density * p.body_drag_area);
        s.aero[0] -= kd * ux;
        s.aero[1] -= kd * uz;
    }
    let d = &s.mass;
    let mut accel = [zero; 3];
    if held.is_none() {
        let rhs: [D; 3] = std::array::from_fn(|i| {
            s.aero[i] - s.bias[i] - d[i][3] * pose.flap_accel + [fx, fz, moment][i]
        });
        let m = d[0][0];
        let (a, b) = (d[0][2], d[1][2]);
        let th = (rhs[2] - (a * rhs[0] + b * rhs[1]) / m) / (d[2][2] - (a * a + b * b) / m);
        accel = [(rhs[0] - a * th) / m, (rhs[1] - b * th) / m, th];
    }
    let flap_torque = d[0][3] * accel[0]
        + d[1][3] * accel[1]
        + d[2][3] * accel[2]
        + d[3][3] * pose.flap_accel
        + s.bias[3]
        - s.aero[3];
    let power = flap_torque * pose.flap_rate;
    let positive = if power.re() > 0.0 { power } else { zero };
    let rate = k.command[0] * TAU;
    let derivative = match held {
        None => [vx, vz, w, accel[0], accel[1], accel[2], rate, positive],
        Some(_) => [body[1], zero, zero, zero, zero, zero, rate, positive],
    };
    Evaluation {
        derivative,
        aero_force: [s.aero[0], s.aero[1]],
        flap_torque,
        power,
        fold_power: -(s.fold_moment * pose.fold_rate),
        angles: [pose.flap, pose.pitch, pose.fold],
        elements,
    }
}
