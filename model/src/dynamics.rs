//! Lagrangian equations of motion of the body with two prescribed wings (docs/model.md §5, (9)).
//!
//! Generalised coordinates q = [X_b, Z_b, θ_b, φ_r, θ_r]. Pitching θ_r moves no mass and
//! no force point (the wing pitches about its quarter-chord line), so its column of every
//! Jacobian is zero and τ_θ = 0; the code therefore carries the four coordinates
//! [X_b, Z_b, θ_b, φ_r] and reports τ_θ = 0.
//! Everything is computed for the left wing and doubled: the right wing is its mirror image.

use nalgebra::{Matrix4, Vector2, Vector3, Vector4};
use serde::{Deserialize, Serialize};
use wide::f64x2;

use crate::aero::ElementConstants;
use crate::disturbance::Disturbance;
use crate::kinematics::{span_direction, WingGeometry, WingPart, WingPose};
use crate::params::{Params, MAX_SEGMENTS};

/// Body state x = [X_b, Z_b, θ_b, Ẋ_b, Ż_b, θ̇_b] in G: m, m, rad, m/s, m/s, rad/s.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct BodyState {
    /// Forward position X_b, m.
    pub x: f64,
    /// Height Z_b, m.
    pub z: f64,
    /// Body pitch θ_b, rad, positive nose-up.
    pub pitch: f64,
    /// Forward velocity Ẋ_b, m/s.
    pub vx: f64,
    /// Vertical velocity Ż_b, m/s.
    pub vz: f64,
    /// Pitch rate θ̇_b, rad/s.
    pub pitch_rate: f64,
}

impl BodyState {
    /// The state as an array [X, Z, θ, Ẋ, Ż, θ̇].
    pub fn to_array(&self) -> [f64; 6] {
        [
            self.x,
            self.z,
            self.pitch,
            self.vx,
            self.vz,
            self.pitch_rate,
        ]
    }
    /// The state from an array [X, Z, θ, Ẋ, Ż, θ̇].
    pub fn from_array(a: [f64; 6]) -> Self {
        Self {
            x: a[0],
            z: a[1],
            pitch: a[2],
            vx: a[3],
            vz: a[4],
            pitch_rate: a[5],
        }
    }
    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.to_array().iter().all(|v| v.is_finite())
    }
    /// The state at position (`x`, `z`) with the reduced state `reduced` = (θ_b, Ẋ, Ż, θ̇_b)
    /// of a shooting node.
    pub fn from_reduced(reduced: &[f64; 4], x: f64, z: f64) -> Self {
        Self {
            x,
            z,
            pitch: reduced[0],
            vx: reduced[1],
            vz: reduced[2],
            pitch_rate: reduced[3],
        }
    }
}

/// Load on one blade element of the left wing at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SegmentLoad {
    /// Aerodynamic force in G, N (one segment of one wing).
    pub force: Vector3<f64>,
    /// Chordwise relative wind along the upper-surface normal, a = w⊥·n̂, m/s.
    pub normal_wind: f64,
    /// Chordwise relative wind from the leading edge, b = −w⊥·ĉ, m/s.
    pub chord_wind: f64,
    /// Quarter-chord point relative to the body centre of mass, in G, m.
    pub position: Vector3<f64>,
}

impl SegmentLoad {
    /// Effective angle of attack α = atan2(a, b) ∈ (−π, π], rad (0 in still air).
    pub fn alpha(&self) -> f64 {
        self.normal_wind.atan2(self.chord_wind)
    }
}

/// The terms of (9) at one instant, for the coordinates [X_b, Z_b, θ_b, φ_r].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Terms {
    /// Mass matrix D(q), kg / kg m / kg m².
    pub mass: Matrix4<f64>,
    /// Velocity-product terms plus gravity, C(q, q̇)q̇ + g(q), N / N m.
    pub bias: Vector4<f64>,
    /// Generalised aerodynamic (and body parasite drag) forces, N / N m.
    pub aero: Vector4<f64>,
    /// Generalised velocities [Ẋ, Ż, θ̇, φ̇].
    pub velocity: Vector4<f64>,
    /// Generalised external forces on [X_b, Z_b, θ_b] of a [`Disturbance`] (its force on
    /// the centre of mass and its pitch moment), N / N m; not part of `aero`.
    pub external: Vector3<f64>,
    /// 1/M, the inverse of the X and Z diagonal of D (body and armwing masses), 1/kg.
    pub inverse_mass: f64,
    /// The inverse of the Schur complement D_θθ − (D_Xθ² + D_Zθ²)/M of the body block,
    /// 1/(kg m²) (see [`PoseTerms::pitch_schur_inverse`]).
    pub pitch_schur_inverse: f64,
    /// Generalised aerodynamic force on the fold angle σ (both handwings), N m.
    pub fold_moment: f64,
    /// Fold rate σ̇, rad/s.
    pub fold_rate: f64,
}

/// Components (along ĉ0 = x̂, along n̂0) of the velocity directions of the wing parts'
/// points in B, the armwing in lane 0 and the handwing in lane 1: per unit θ̇_b at the
/// part's root (⊥origin) and per metre outboard (⊥ŝ), per unit φ̇ at the root
/// (∂origin/∂φ) and per metre outboard (ŝ').
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PartProjections {
    /// ⊥origin·(ĉ0, n̂0), m.
    pub pitch_root: (f64x2, f64x2),
    /// ⊥ŝ·(ĉ0, n̂0).
    pub pitch_span: (f64x2, f64x2),
    /// ∂origin/∂φ·(ĉ0, n̂0), m.
    pub flap_root: (f64x2, f64x2),
    /// ŝ'·(ĉ0, n̂0).
    pub flap_span: (f64x2, f64x2),
    /// z component of n̂0 in B (its x component is zero).
    pub normal_z: f64x2,
}

/// Everything of (9) that depends on the pose only: the wing geometry, its projections,
/// and the point-mass terms in B as polynomials in the pitch rate w (coefficients of
/// w², w, 1). One evaluation serves every body state at the same phase.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PoseTerms {
    /// The wing's geometry in B.
    pub geometry: WingGeometry,
    /// The armwing's (lane 0) and the handwing's (lane 1) projections.
    pub parts: PartProjections,
    /// D_θθ, kg m².
    pub pitch_inertia: f64,
    /// D_φφ, kg m².
    pub flap_inertia: f64,
    /// D_θφ, kg m².
    pub pitch_flap: f64,
    /// 1/(D_θθ − (D_Xθ² + D_Zθ²)/M), the inverse Schur complement of the body block of D,
    /// 1/(kg m²). D_Xθ² + D_Zθ² is the squared length of the θ column, which the body
    /// rotation does not change: it depends on the pose only.
    pub pitch_schur_inverse: f64,
    /// (x, z) in B of D's θ column in its X, Z rows (R of it is in G), kg m.
    pub pitch_column: (f64, f64),
    /// (x, z) in B of D's φ column in its X, Z rows, kg m.
    pub flap_column: (f64, f64),
    /// (x, z) in B of the X, Z velocity-product bias, by powers of w, N.
    pub bias_xz: [(f64, f64); 3],
    /// θ-row velocity-product bias (without gravity) by powers of w, N m.
    pub bias_pitch: [f64; 3],
    /// φ-row velocity-product bias (without gravity) by powers of w, N m.
    pub bias_flap: [f64; 3],
}

/// Accelerations, torques and powers of free flight at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeFlight {
    /// Body accelerations [Ẍ, Z̈, θ̈], m/s², m/s², rad/s².
    pub body_accel: Vector3<f64>,
    /// Flapping joint torque τ_φ of both wings together, N m.
    pub flap_torque: f64,
    /// Instantaneous wing power P_tot = τ_w·q̇_w, W.
    pub power: f64,
    /// Power of the aerodynamic generalised forces f_aero·q̇, W.
    pub aero_power: f64,
    /// Power the fold hinges would need, −M_σ σ̇ (both wings), W.
    pub fold_power: f64,
    /// Total aerodynamic force on both wings in G, [X, Z], N.
    pub aero_force: Vector2<f64>,
}

/// Loads of the clamped-body mode (body held by the balance) at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClampedLoads {
    /// Aerodynamic force on both wings in G, [X, Z], N.
    pub aero_force: Vector2<f64>,
    /// Force the robot exerts on the balance in G, [X, Z], N: aerodynamic plus wing
    /// inertia, with the robot's static weight tared out.
    pub balance_force: Vector2<f64>,
    /// Nose-up moment the robot exerts on the balance about the body centre of mass,
    /// N m (aerodynamic, wing inertia and the moment of the moving wing weight).
    pub balance_pitch_moment: f64,
    /// Flapping joint torque τ_φ of both wings, N m.
    pub flap_torque: f64,
    /// Instantaneous wing power P_tot, W.
    pub power: f64,
    /// Power the fold hinges would need, W.
    pub fold_power: f64,
}

/// The wing–body model with its derived constants, ready to evaluate (9).
#[derive(Debug, Clone)]
pub struct WingBody {
    params: Params,
    element: ElementConstants,
    stations: [f64; MAX_SEGMENTS],
    armwing: usize,
    /// Moments Σm, Σm r, Σm r² of the armwing point masses of both wings (kg, kg m, kg m²).
    mass_moments: (f64, f64, f64),
    /// 1/M: the inverse of the body mass plus the armwing point masses, 1/kg.
    inverse_mass: f64,
    /// Spanwise coordinate ρ from the root of its part of the k-th armwing element
    /// (lane 0) and of the k-th handwing element (lane 1), m: each part has N/2.
    lanes: Vec<f64x2>,
}

/// B-frame image of a pitch rotation: R(θ)ᵀ R'(θ) p = (−p_z, 0, p_x), the velocity per unit
/// θ̇_b of the point p.
#[inline]
fn pitch_velocity(p: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(-p.z, 0.0, p.x)
}

/// Sums of the element forces of each part (armwing in lane 0, handwing in lane 1),
/// written F_i = ĉ0 G_c,i + n̂0 G_n,i in B (ĉ0 = x̂): Σ G_c, Σ G_n, Σ ρ G_c, Σ ρ G_n.
#[derive(Default)]
struct PartSums {
    chord: f64x2,
    normal: f64x2,
    chord_moment: f64x2,
    normal_moment: f64x2,
}

/// Rotation R(θ) of a body vector into G: (cθ v_x − sθ v_z, v_y, sθ v_x + cθ v_z).
#[inline]
fn rotate(s: f64, c: f64, v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(c * v.x - s * v.z, v.y, s * v.x + c * v.z)
}

impl WingBody {
    /// Builds the model from validated parameters.
    pub fn new(params: Params) -> Self {
        let mut stations = [0.0; MAX_SEGMENTS];
        for (i, r) in stations.iter_mut().enumerate().take(params.segments) {
            *r = params.station(i);
        }
        let mw = 2.0 * params.point_mass();
        let arm = &stations[..params.armwing_segments()];
        let mass_moments = (
            mw * arm.len() as f64,
            mw * arm.iter().sum::<f64>(),
            mw * arm.iter().map(|r| r * r).sum::<f64>(),
        );
        let wrist = 0.5 * params.semispan();
        // ρ = r − root of the k-th element of each part, the two parts side by side.
        let half = params.armwing_segments();
        let lanes = (0..half)
            .map(|k| f64x2::new([stations[k], stations[half + k] - wrist]))
            .collect();
        Self {
            element: ElementConstants::new(&params),
            stations,
            lanes,
            armwing: params.armwing_segments(),
            inverse_mass: 1.0 / (params.body_mass() + mass_moments.0),
            mass_moments,
            params,
        }
    }

    /// The parameters this model was built from.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// Computes every term of (9) for body state `body` and wing pose `pose`, and,
    /// if `segments` is given, the load on each blade element of the left wing.
    ///
    /// The aerodynamics are evaluated in the body frame B, where the wing geometry depends
    /// on the pose only and the body enters through its velocity in B. Along a wing part
    /// (armwing or handwing) the element velocity and every Jacobian column are linear in
    /// the spanwise coordinate, so each element reduces to a few scalars and the generalised
    /// forces follow from four sums per part: no per-element vectors, and no trigonometry
    /// per element (the segment pitch angles follow from the angle-addition recurrence).
    /// The armwing point masses enter through their moments Σm, Σm r, Σm r².
    pub fn terms(
        &self,
        body: &BodyState,
        pose: &WingPose,
        segments: Option<&mut [SegmentLoad]>,
    ) -> Terms {
        self.terms_at(body, &self.pose_terms(pose), segments)
    }

    /// The part of (9) that depends on the pose only, for [`WingBody::terms_at`].
    pub fn pose_terms(&self, pose: &WingPose) -> PoseTerms {
        let mut terms = PoseTerms::default();
        self.pose_terms_into(pose, &mut terms);
        terms
    }

    /// [`WingBody::pose_terms`] written into `out` field by field (the hot path builds
    /// them in place, with no copy of the whole).
    #[inline]
    pub fn pose_terms_into(&self, pose: &WingPose, out: &mut PoseTerms) {
        out.geometry = WingGeometry::new(&self.params, pose);
        let geometry = &out.geometry;
        let (arm, hand) = (&geometry.arm, &geometry.hand);
        let along = |part: &WingPart, v: Vector3<f64>| (v.x, v.dot(&part.normal0));
        let pair = |v: &dyn Fn(&WingPart) -> Vector3<f64>| {
            let ((ac, an), (hc, hn)) = (along(arm, v(arm)), along(hand, v(hand)));
            (f64x2::new([ac, hc]), f64x2::new([an, hn]))
        };
        let parts = PartProjections {
            pitch_root: pair(&|p| pitch_velocity(&p.origin)),
            pitch_span: pair(&|p| pitch_velocity(&p.span)),
            flap_root: pair(&|p| p.flap_origin),
            flap_span: pair(&|p| p.dspan),
            normal_z: f64x2::new([arm.normal0.z, hand.normal0.z]),
        };
        // Armwing point masses (both wings) at p = p_sh + r ŝ_a, Jacobian J = [x̂, ẑ, A + rB,
        // rC] in G with A = R'p_sh, B = R'ŝ_a, C = Rŝ'_a. R'v = R⊥(v) with ⊥(v) = (−v_z, 0,
        // v_x), so every dot product among A, B, C is the B-frame one of ⊥p_sh, ⊥ŝ_a, ŝ'_a.
        // The velocity-product bias is J̇q̇ = R(E + r F) with E = −w² p_sh and
        // F = −w² xz(ŝ_a) + 2wφ̇ ⊥ŝ'_a − φ̇² ŝ_a (R'' = −R on xz, ŝ'' = −ŝ): polynomials in
        // the pitch rate w with pose-only coefficients.
        let (m0, m1, m2) = self.mass_moments;
        let phi = pose.flap_rate;
        let (p_sh, s_a, c) = (arm.origin, arm.span, arm.dspan);
        let (pa, pb) = (pitch_velocity(&p_sh), pitch_velocity(&s_a));
        let s_xz = Vector3::new(s_a.x, 0.0, s_a.z);
        let dperp = pitch_velocity(&c);
        let xz = |v: Vector3<f64>| (v.x, v.z);
        // Σ m (E + rF) = −w² (m0 p_sh + m1 xz ŝ) + w 2φ̇ m1 ⊥ŝ' − φ̇² m1 ŝ.
        let bias_xz = [
            xz(-(p_sh * m0 + s_xz * m1)),
            xz(dperp * (2.0 * phi * m1)),
            xz(-s_a * (phi * phi * m1)),
        ];
        // (m0 A + m1 B)·(E + rF) summed over the masses, and m1 C·E + m2 C·F, by powers of w.
        let bias_pitch = [
            -(m0 * pa.dot(&p_sh) + m1 * (pa.dot(&s_xz) + pb.dot(&p_sh)) + m2 * pb.dot(&s_xz)),
            2.0 * phi * (m1 * pa.dot(&dperp) + m2 * pb.dot(&dperp)),
            -phi * phi * (m1 * pa.dot(&s_a) + m2 * pb.dot(&s_a)),
        ];
        let bias_flap = [
            -(m1 * c.dot(&p_sh) + m2 * c.dot(&s_xz)),
            2.0 * phi * m2 * c.dot(&dperp),
            -phi * phi * m2 * c.dot(&s_a),
        ];
        out.pitch_inertia = self.params.body_pitch_inertia
            + m0 * pa.dot(&pa)
            + 2.0 * m1 * pa.dot(&pb)
            + m2 * pb.dot(&pb);
        out.flap_inertia = m2 * c.dot(&c);
        out.pitch_flap = m1 * pa.dot(&c) + m2 * pb.dot(&c);
        out.pitch_column = xz(pa * m0 + pb * m1);
        let (cx, cz) = out.pitch_column;
        out.pitch_schur_inverse =
            1.0 / (out.pitch_inertia - (cx * cx + cz * cz) * self.inverse_mass);
        out.flap_column = xz(c * m1);
        out.bias_xz = bias_xz;
        out.bias_pitch = bias_pitch;
        out.bias_flap = bias_flap;
        out.parts = parts;
    }

    /// [`WingBody::terms`] from the precomputed pose-only part (the same terms, without
    /// recomputing what depends on the pose only).
    pub fn terms_at(
        &self,
        body: &BodyState,
        pose_terms: &PoseTerms,
        segments: Option<&mut [SegmentLoad]>,
    ) -> Terms {
        self.assemble_terms(body, pose_terms, &Disturbance::NONE, segments)
    }

    /// [`WingBody::terms_at`] under the disturbance `disturbance`: the blade elements and
    /// the body drag see the air moving at the gust velocity, and the external force and
    /// moment become [`Terms::external`].
    pub fn terms_disturbed(
        &self,
        body: &BodyState,
        pose_terms: &PoseTerms,
        disturbance: &Disturbance,
        segments: Option<&mut [SegmentLoad]>,
    ) -> Terms {
        self.assemble_terms(body, pose_terms, disturbance, segments)
    }

    /// The body of [`WingBody::terms_at`], inlined into its callers: in free flight without
    /// segment loads the compiler drops the per-element output and keeps only the terms
    /// the solve reads.
    #[inline(always)]
    fn assemble_terms(
        &self,
        body: &BodyState,
        pose_terms: &PoseTerms,
        disturbance: &Disturbance,
        segments: Option<&mut [SegmentLoad]>,
    ) -> Terms {
        let pose = &pose_terms.geometry.pose;
        let (sb, cb) = libm::sincos(body.pitch);
        // The body's velocity through the air (v − W: exactly v when the gust is zero).
        let (gx, gz) = disturbance.gust();
        let air = (body.vx - gx, body.vz - gz);
        let sums = self.element_sums(body, air, (sb, cb), pose_terms, segments);
        let (aero, fold_moment) = self.aero_forces(air, (sb, cb), pose_terms, &sums);
        let (mass, bias) = self.mass_terms(body.pitch_rate, (sb, cb), pose_terms);
        Terms {
            mass,
            bias,
            aero,
            velocity: Vector4::new(body.vx, body.vz, body.pitch_rate, pose.flap_rate),
            external: Vector3::new(
                disturbance.external_force_x,
                disturbance.external_force_z,
                disturbance.external_pitch_moment,
            ),
            fold_moment,
            fold_rate: pose.fold_rate,
            inverse_mass: self.inverse_mass,
            pitch_schur_inverse: pose_terms.pitch_schur_inverse,
        }
    }

    /// The blade elements of both parts: their forces summed (and, with `segments`, each
    /// element's load written out). `(vx, vz)` is the body's velocity through the air in G
    /// (m/s), `(sb, cb)` = (sin θ_b, cos θ_b).
    #[inline(always)]
    fn element_sums(
        &self,
        body: &BodyState,
        (vx, vz): (f64, f64),
        (sb, cb): (f64, f64),
        pose_terms: &PoseTerms,
        segments: Option<&mut [SegmentLoad]>,
    ) -> PartSums {
        let geometry = &pose_terms.geometry;
        let pose = &geometry.pose;
        let w = body.pitch_rate;
        let flap_rate = pose.flap_rate;
        // Body velocity through the air in B: Rᵀ (Ẋ − W_X, 0, Ż − W_Z).
        let (ux, uz) = (cb * vx + sb * vz, cb * vz - sb * vx);

        // Element velocity in B along each part, V0 + ρ V1, by its components along
        // ĉ0 = x̂ and n̂0: V0 = u + w ⊥origin + φ̇ ∂origin/∂φ, V1 = w ⊥ŝ + (φ̇ + σ̇) ŝ'.
        // Lane 0 is the armwing, lane 1 the handwing (which also turns with σ̇).
        let proj = &pose_terms.parts;
        let (w2, flap2) = (f64x2::splat(w), f64x2::splat(flap_rate));
        let span_rate = f64x2::new([flap_rate, flap_rate + pose.fold_rate]);
        let mix = |(pc, pn): (f64x2, f64x2), (fc, fn_): (f64x2, f64x2), rate: f64x2| {
            (pc * w2 + fc * rate, pn * w2 + fn_ * rate)
        };
        let (vc0, vn0) = mix(proj.pitch_root, proj.flap_root, flap2);
        let (vc1, vn1) = mix(proj.pitch_span, proj.flap_span, span_rate);
        let (vc0, vn0) = (
            f64x2::splat(ux) + vc0,
            f64x2::splat(uz) * proj.normal_z + vn0,
        );
        // The k-th element of both parts at once: their pitch sines and cosines by the
        // recurrence θ → θ + δ.
        let (arm, hand) = (&geometry.arm, &geometry.hand);
        let (sd, cd) = geometry.pitch_step;
        let (sd, cd) = (f64x2::splat(sd), f64x2::splat(cd));
        let mut s = f64x2::new([arm.first_pitch.0, hand.first_pitch.0]);
        let mut c = f64x2::new([arm.first_pitch.1, hand.first_pitch.1]);
        let mut sums = PartSums::default();
        let mut out = segments;
        for (k, &rho) in self.lanes.iter().enumerate() {
            let (vc, vn) = (vc0 + rho * vc1, vn0 + rho * vn1);
            // ĉ = c ĉ0 + s n̂0, n̂ = c n̂0 − s ĉ0; a = w⊥·n̂ = −v·n̂, b = −w⊥·ĉ = v·ĉ.
            let a = s * vc - c * vn;
            let b = c * vc + s * vn;
            let (fc, fn_) = self.element.components_x2(a, b);
            // F = ĉ fc + n̂ fn = ĉ0 gc + n̂0 gn.
            let gc = c * fc - s * fn_;
            let gn = s * fc + c * fn_;
            sums.chord += gc;
            sums.normal += gn;
            sums.chord_moment += rho * gc;
            sums.normal_moment += rho * gn;
            if let Some(out) = out.as_deref_mut() {
                let (a, b, gc, gn) = (a.to_array(), b.to_array(), gc.to_array(), gn.to_array());
                let rho = rho.to_array();
                for (j, part) in [arm, hand].into_iter().enumerate() {
                    let force = Vector3::new(gc[j], 0.0, 0.0) + part.normal0 * gn[j];
                    out[j * self.armwing + k] = SegmentLoad {
                        force: rotate(sb, cb, &force),
                        normal_wind: a[j],
                        chord_wind: b[j],
                        position: rotate(sb, cb, &(part.origin + part.span * rho[j])),
                    };
                }
            }
            (s, c) = (s * cd + c * sd, c * cd - s * sd);
        }
        sums
    }

    /// The generalised aerodynamic forces (X, Z, θ, φ; with the body drag on the body's
    /// velocity through the air `(vx, vz)`, m/s in G) of the element sums, and the
    /// fold-hinge moment.
    #[inline(always)]
    fn aero_forces(
        &self,
        (vx, vz): (f64, f64),
        (sb, cb): (f64, f64),
        pose_terms: &PoseTerms,
        sums: &PartSums,
    ) -> (Vector4<f64>, f64) {
        let p = &self.params;
        let proj = &pose_terms.parts;
        // The rotation R(θ_b) of a B-frame (x, z) pair into G.
        let to_g = |(x, z): (f64, f64)| (cb * x - sb * z, sb * x + cb * z);
        // Σ F = ĉ0 S_c + n̂0 S_n and Σ ρ F = ĉ0 T_c + n̂0 T_n of each part, and the
        // generalised forces they give (both wings: twice the left wing's X, Z, θ, φ and σ
        // parts).
        let sum = (sums.chord, sums.normal);
        let moment = (sums.chord_moment, sums.normal_moment);
        let on = |(x, n): (f64x2, f64x2), (cx, cn): (f64x2, f64x2)| x * cx + n * cn;
        let (fx, fz) = to_g((sum.0.reduce_add(), (sum.1 * proj.normal_z).reduce_add()));
        let fold = on(moment, proj.flap_span);
        let mut aero = Vector4::new(
            2.0 * fx,
            2.0 * fz,
            2.0 * (on(sum, proj.pitch_root) + on(moment, proj.pitch_span)).reduce_add(),
            2.0 * (on(sum, proj.flap_root) + fold).reduce_add(),
        );
        let fold_moment = 2.0 * fold.to_array()[1];
        if p.body_drag_area > 0.0 {
            let k = 0.5 * p.air_density * p.body_drag_area * vx.hypot(vz);
            aero[0] -= k * vx;
            aero[1] -= k * vz;
        }
        (aero, fold_moment)
    }

    /// The point masses: the mass matrix and the bias (gravity and velocity products) of
    /// (9), from the pose-only terms rotated by θ_b and weighted by powers of the pitch
    /// rate `w`.
    #[inline(always)]
    fn mass_terms(
        &self,
        w: f64,
        (sb, cb): (f64, f64),
        pose_terms: &PoseTerms,
    ) -> (Matrix4<f64>, Vector4<f64>) {
        let p = &self.params;
        let to_g = |(x, z): (f64, f64)| (cb * x - sb * z, sb * x + cb * z);
        let (m0, g) = (self.mass_moments.0, p.gravity);
        let mb = p.body_mass();
        let pitch_column = to_g(pose_terms.pitch_column);
        let flap_column = to_g(pose_terms.flap_column);
        let powers = [w * w, w, 1.0];
        let poly = |k: &[f64; 3]| k[0] * powers[0] + k[1] * powers[1] + k[2];
        let [b2, b1, b0] = pose_terms.bias_xz;
        let bias_xz = to_g((
            b2.0 * powers[0] + b1.0 * w + b0.0,
            b2.1 * powers[0] + b1.1 * w + b0.1,
        ));
        let mut mass = Matrix4::zeros();
        mass[(0, 0)] = mb + m0;
        mass[(1, 1)] = mb + m0;
        mass[(2, 2)] = pose_terms.pitch_inertia;
        mass[(3, 3)] = pose_terms.flap_inertia;
        mass[(0, 2)] = pitch_column.0;
        mass[(1, 2)] = pitch_column.1;
        mass[(0, 3)] = flap_column.0;
        mass[(1, 3)] = flap_column.1;
        mass[(2, 3)] = pose_terms.pitch_flap;
        for (i, j) in [(0, 2), (1, 2), (0, 3), (1, 3), (2, 3)] {
            mass[(j, i)] = mass[(i, j)];
        }
        let bias = Vector4::new(
            bias_xz.0,
            (mb + m0) * g + bias_xz.1,
            poly(&pose_terms.bias_pitch) + g * pitch_column.1,
            poly(&pose_terms.bias_flap) + g * flap_column.1,
        );
        (mass, bias)
    }

    /// Free flight: solves (9) for the body accelerations and the joint torque.
    pub fn free_flight(&self, body: &BodyState, pose: &WingPose) -> FreeFlight {
        let t = self.terms(body, pose, None);
        Self::solve_free(&t, pose.flap_accel)
    }

    /// [`WingBody::free_flight`] from the precomputed pose-only terms.
    pub fn free_flight_at(&self, body: &BodyState, pose_terms: &PoseTerms) -> FreeFlight {
        self.free_flight_disturbed(body, pose_terms, &Disturbance::NONE)
    }

    /// [`WingBody::free_flight_at`] under the disturbance `disturbance`.
    pub fn free_flight_disturbed(
        &self,
        body: &BodyState,
        pose_terms: &PoseTerms,
        disturbance: &Disturbance,
    ) -> FreeFlight {
        let t = self.assemble_terms(body, pose_terms, disturbance, None);
        Self::solve_free(&t, pose_terms.geometry.pose.flap_accel)
    }

    /// Free-flight solution from precomputed terms and the prescribed φ̈.
    #[inline]
    pub fn solve_free(t: &Terms, flap_accel: f64) -> FreeFlight {
        let d = &t.mass;
        let d_bw = d.fixed_view::<3, 1>(0, 3).into_owned();
        let rhs: Vector3<f64> = with_external(
            t.aero.fixed_rows::<3>(0) - t.bias.fixed_rows::<3>(0) - d_bw * flap_accel,
            &t.external,
        );
        let body_accel = solve_body_block(d, &rhs, t.inverse_mass, t.pitch_schur_inverse);
        let flap_torque = d_bw.dot(&body_accel) + d[(3, 3)] * flap_accel + t.bias[3] - t.aero[3];
        let power = flap_torque * t.velocity[3];
        FreeFlight {
            body_accel,
            flap_torque,
            power,
            aero_power: t.aero.dot(&t.velocity),
            fold_power: -t.fold_moment * t.fold_rate,
            aero_force: Vector2::new(t.aero[0], t.aero[1]),
        }
    }

    /// Clamped body: the body moves at the fixed velocity in `body` (a wind tunnel at
    /// speed `body.vx`, mount pitch `body.pitch`) with no acceleration; returns the
    /// balance loads, the joint torque and the power.
    pub fn clamped(&self, body: &BodyState, pose: &WingPose) -> ClampedLoads {
        let t = self.terms(body, pose, None);
        Self::solve_clamped(&self.params, &t, pose.flap_accel)
    }

    /// Clamped-body solution from precomputed terms and the prescribed φ̈.
    pub fn solve_clamped(params: &Params, t: &Terms, flap_accel: f64) -> ClampedLoads {
        let d = &t.mass;
        // Constraint force the balance applies: Q_b = D_bw φ̈ + (Cq̇ + g)_b − f_aero,b.
        // The robot pushes on the balance with −Q_b; tare the static weight m g.
        // An external load on the body goes to the balance too.
        let on_balance = with_external(
            Vector3::from_fn(|k, _| t.aero[k] - t.bias[k] - d[(k, 3)] * flap_accel),
            &t.external,
        );
        let flap_torque = d[(3, 3)] * flap_accel + t.bias[3] - t.aero[3];
        ClampedLoads {
            aero_force: Vector2::new(t.aero[0], t.aero[1]),
            balance_force: Vector2::new(on_balance[0], on_balance[1] + params.weight()),
            balance_pitch_moment: on_balance[2],
            flap_torque,
            power: flap_torque * t.velocity[3],
            fold_power: -t.fold_moment * t.fold_rate,
        }
    }

    /// Linear momentum [p_X, p_Z] of body and wings, kg m/s: the X and Z rows of D q̇.
    pub fn linear_momentum(&self, body: &BodyState, pose: &WingPose) -> Vector2<f64> {
        let t = self.terms(body, pose, None);
        let m = t.mass * t.velocity;
        Vector2::new(m[0], m[1])
    }

    /// Kinetic plus potential energy ½q̇ᵀDq̇ + Σ m g z of body and wings, J.
    pub fn energy(&self, body: &BodyState, pose: &WingPose) -> f64 {
        let p = &self.params;
        let t = self.terms(body, pose, None);
        let kinetic = 0.5 * t.velocity.dot(&(t.mass * t.velocity));
        let (sb, cb) = body.pitch.sin_cos();
        let (span_arm, _) = span_direction(pose.flap);
        let shoulder = Vector3::new(p.shoulder_x, 0.0, p.shoulder_z);
        let wing_height: f64 = (0..self.armwing)
            .map(|i| rotate(sb, cb, &(shoulder + span_arm * self.stations[i])).z)
            .sum();
        let potential = p.gravity * (p.total_mass * body.z + 2.0 * p.point_mass() * wing_height);
        kinetic + potential
    }
}

/// `forces` plus the generalised external forces `external`; `forces` itself, bit for bit,
/// when they are zero (adding +0 would turn a −0 into +0).
#[inline(always)]
fn with_external(forces: Vector3<f64>, external: &Vector3<f64>) -> Vector3<f64> {
    if *external == Vector3::zeros() {
        forces
    } else {
        forces + external
    }
}

/// Solves D_bb a = `rhs` for the body accelerations, where D_bb is the body block of the
/// mass matrix `d`. Its X and Z columns of the Jacobians are the orthogonal unit vectors
/// x̂ and ẑ, so D_bb = [[M, 0, d_xθ], [0, M, d_zθ], [d_xθ, d_zθ, d_θθ]]: eliminating X and Z
/// leaves one scalar equation for θ̈ (the Schur complement, positive since D is).
/// `inverse_mass` is 1/M and `schur_inverse` the inverse Schur complement, both known
/// before the state is (so the solve has no division).
#[inline]
fn solve_body_block(
    d: &Matrix4<f64>,
    rhs: &Vector3<f64>,
    inverse_mass: f64,
    schur_inverse: f64,
) -> Vector3<f64> {
    debug_assert!(d[(0, 1)] == 0.0 && d[(1, 0)] == 0.0 && d[(0, 0)] == d[(1, 1)]);
    let (a, b) = (d[(0, 2)], d[(1, 2)]);
    let pitch = (rhs[2] - (a * rhs[0] + b * rhs[1]) * inverse_mass) * schur_inverse;
    Vector3::new(
        (rhs[0] - a * pitch) * inverse_mass,
        (rhs[1] - b * pitch) * inverse_mass,
        pitch,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::ElementFrame;

    /// R'(θ) v, the derivative of the rotation with respect to θ applied to v.
    #[inline]
    fn rotate_rate(s: f64, c: f64, v: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(-s * v.x - c * v.z, 0.0, c * v.x - s * v.z)
    }

    use crate::kinematics::WingCommand;

    impl WingBody {
        /// Reference form of [`WingBody::terms`]: the per-point Lagrangian sums written out.
        /// Computes every term of (9) for body state `body` and wing pose `pose`, and,
        /// if `segments` is given, the load on each blade element of the left wing.
        fn terms_reference(
            &self,
            body: &BodyState,
            pose: &WingPose,
            mut segments: Option<&mut [SegmentLoad]>,
        ) -> Terms {
            let p = &self.params;
            let n = p.segments;
            let (sb, cb) = body.pitch.sin_cos();
            let shoulder = Vector3::new(p.shoulder_x, 0.0, p.shoulder_z);
            let (span_arm, dspan_arm) = span_direction(pose.flap);
            let (span_hand, dspan_hand) = span_direction(pose.flap + pose.fold);
            let body_velocity = Vector3::new(body.vx, 0.0, body.vz);
            let w = body.pitch_rate;
            let wrist = 0.5 * p.semispan();
            let flap_rate = pose.flap_rate;

            let mut mass = Matrix4::zeros();
            mass[(0, 0)] = p.body_mass();
            mass[(1, 1)] = p.body_mass();
            mass[(2, 2)] = p.body_pitch_inertia;
            let mut bias = Vector4::new(0.0, p.body_mass() * p.gravity, 0.0, 0.0);
            let mut aero = Vector4::zeros();
            let mut fold_moment = 0.0;

            // Segment pitch θ_i = θ_r + i δ: sines and cosines by the angle-addition recurrence.
            let step = if n > 1 {
                pose.pitch * (pose.twist_ratio - 1.0) / (n - 1) as f64
            } else {
                0.0
            };
            let (sin_step, cos_step) = step.sin_cos();
            let (mut sin_t, mut cos_t) = pose.pitch.sin_cos();

            // Both wings: twice the left wing's X, Z, θ and φ parts.
            let mw = 2.0 * p.point_mass();
            let g = p.gravity;
            for i in 0..n {
                let r = self.stations[i];
                let hand = i >= self.armwing;
                // Position in B and its partial derivatives with respect to φ and σ.
                let (span, pos_b, dpos_dflap, dpos_dfold) = if hand {
                    let out = r - wrist;
                    (
                        span_hand,
                        shoulder + span_arm * wrist + span_hand * out,
                        dspan_arm * wrist + dspan_hand * out,
                        dspan_hand * out,
                    )
                } else {
                    (
                        span_arm,
                        shoulder + span_arm * r,
                        dspan_arm * r,
                        Vector3::zeros(),
                    )
                };
                // Jacobian columns in G.
                let col_pitch = rotate_rate(sb, cb, &pos_b);
                let col_flap = rotate(sb, cb, &dpos_dflap);
                let col_fold = rotate(sb, cb, &dpos_dfold);
                let velocity = body_velocity
                    + col_pitch * w
                    + col_flap * flap_rate
                    + col_fold * pose.fold_rate;

                // Element frame: ĉ0 = x̂_B, n̂0 = x̂ × ŝ, pitched by θ_i about ŝ.
                let normal0 = Vector3::new(0.0, -span.z, span.y);
                let chord_b = Vector3::new(cos_t, 0.0, 0.0) + normal0 * sin_t;
                let normal_b = normal0 * cos_t - Vector3::new(sin_t, 0.0, 0.0);
                let frame = ElementFrame {
                    span: rotate(sb, cb, &span),
                    chord: rotate(sb, cb, &chord_b),
                    normal: rotate(sb, cb, &normal_b),
                };
                let load = self.element.force(&velocity, &frame);
                let f = load.force;
                aero[0] += 2.0 * f.x;
                aero[1] += 2.0 * f.z;
                aero[2] += 2.0 * f.dot(&col_pitch);
                aero[3] += 2.0 * f.dot(&col_flap);
                fold_moment += 2.0 * f.dot(&col_fold);
                if let Some(out) = segments.as_deref_mut() {
                    out[i] = SegmentLoad {
                        force: f,
                        normal_wind: load.normal_wind,
                        chord_wind: load.chord_wind,
                        position: rotate(sb, cb, &pos_b),
                    };
                }

                if !hand {
                    // Armwing point mass: J = [x̂, ẑ, R'r, R ∂r/∂φ]; J̇q̇ from R'' = −R (xz) and ŝ'' = −ŝ.
                    let cols = [
                        Vector3::new(1.0, 0.0, 0.0),
                        Vector3::new(0.0, 0.0, 1.0),
                        col_pitch,
                        col_flap,
                    ];
                    for a in 0..4 {
                        for b in a..4 {
                            let d = mw * cols[a].dot(&cols[b]);
                            mass[(a, b)] += d;
                            if a != b {
                                mass[(b, a)] += d;
                            }
                        }
                    }
                    let pos_g_xz = rotate(sb, cb, &pos_b);
                    let accel_bias = Vector3::new(-pos_g_xz.x, 0.0, -pos_g_xz.z) * (w * w)
                        + rotate_rate(sb, cb, &dpos_dflap) * (2.0 * w * flap_rate)
                        - rotate(sb, cb, &(span_arm * r)) * (flap_rate * flap_rate);
                    for a in 0..4 {
                        bias[a] += mw * (cols[a].dot(&accel_bias) + g * cols[a].z);
                    }
                }
                // Next segment's pitch.
                let s_next = sin_t * cos_step + cos_t * sin_step;
                cos_t = cos_t * cos_step - sin_t * sin_step;
                sin_t = s_next;
            }
            if p.body_drag_area > 0.0 {
                let speed = body_velocity.norm();
                let k = 0.5 * p.air_density * p.body_drag_area * speed;
                aero[0] -= k * body.vx;
                aero[1] -= k * body.vz;
            }
            // The body block's inverse mass and Schur complement from D itself.
            let inverse_mass = 1.0 / mass[(0, 0)];
            let (a, b) = (mass[(0, 2)], mass[(1, 2)]);
            let schur = mass[(2, 2)] - (a * a + b * b) * inverse_mass;
            Terms {
                mass,
                bias,
                aero,
                velocity: Vector4::new(body.vx, body.vz, body.pitch_rate, flap_rate),
                external: Vector3::zeros(),
                fold_moment,
                fold_rate: pose.fold_rate,
                inverse_mass,
                pitch_schur_inverse: 1.0 / schur,
            }
        }
    }

    #[test]
    fn body_block_solve_equals_lu() {
        let model = WingBody::new(Params::default());
        let body = BodyState {
            pitch: 0.7,
            pitch_rate: -3.0,
            vx: 5.0,
            ..BodyState::default()
        };
        let cmd = WingCommand {
            frequency_hz: 9.0,
            pitch_phase: 0.3,
            pitch_offset: 0.2,
            twist_ratio: 1.5,
            fold_amplitude: 0.8,
        };
        let pose = WingPose::at_phase(model.params(), &cmd, 1.1, 60.0);
        let t = model.terms(&body, &pose, None);
        let rhs = Vector3::new(0.3, -0.2, 1e-3);
        let d_bb = t.mass.fixed_view::<3, 3>(0, 0).into_owned();
        let lu = d_bb.lu().solve(&rhs).unwrap();
        let fast = solve_body_block(&t.mass, &rhs, t.inverse_mass, t.pitch_schur_inverse);
        assert!((fast - lu).amax() < 1e-12 * lu.amax(), "{fast} vs {lu}");
    }

    #[test]
    fn fast_terms_equal_the_per_point_sums() {
        let model = WingBody::new(Params {
            shoulder_x: 0.012,
            shoulder_z: -0.007,
            body_drag_area: 1e-3,
            ..Params::default()
        });
        let body = BodyState {
            x: 0.1,
            z: -0.2,
            pitch: 0.35,
            vx: 4.0,
            vz: -0.6,
            pitch_rate: 2.5,
        };
        let cmd = WingCommand {
            frequency_hz: 9.0,
            pitch_phase: 0.3,
            pitch_offset: 0.2,
            twist_ratio: 2.5,
            fold_amplitude: 1.0,
        };
        for k in 0..16 {
            let pose = WingPose::at_phase(model.params(), &cmd, 0.4 * k as f64, 56.0);
            let mut sa = [SegmentLoad::default(); MAX_SEGMENTS];
            let mut sb = [SegmentLoad::default(); MAX_SEGMENTS];
            let a = model.terms(&body, &pose, Some(&mut sa[..]));
            let b = model.terms_reference(&body, &pose, Some(&mut sb[..]));
            assert!((a.mass - b.mass).amax() < 1e-15, "{} vs {}", a.mass, b.mass);
            assert!((a.bias - b.bias).amax() < 1e-13, "{} vs {}", a.bias, b.bias);
            assert!((a.aero - b.aero).amax() < 1e-13);
            assert!((a.fold_moment - b.fold_moment).abs() < 1e-14);
            assert!((a.inverse_mass - b.inverse_mass).abs() < 1e-15 * b.inverse_mass);
            let schur = (a.pitch_schur_inverse - b.pitch_schur_inverse).abs();
            assert!(schur < 1e-13 * b.pitch_schur_inverse);
            for i in 0..10 {
                assert!((sa[i].force - sb[i].force).amax() < 1e-14);
                assert!((sa[i].position - sb[i].position).amax() < 1e-15);
                assert!((sa[i].alpha() - sb[i].alpha()).abs() < 1e-13);
            }
        }
    }
}
