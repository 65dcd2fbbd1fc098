//! A flown system read back: the CSV the FMPy scripts write (examples/fly_by_hand.py and
//! examples/fly_ssp.py: t, x, z, pitch, vx, vz, pitch_rate, phase, frequency,
//! pitch_offset, pitch_phase), its wingbeat starts (where the phase wraps past 0,
//! interpolated to the crossing), and the bands a flight about a trim is judged by.

use std::f64::consts::TAU;
use std::path::Path;

use crate::error::SspError;

/// The columns of a flight CSV, in order.
pub const COLUMNS: [&str; 11] = [
    "t",
    "x",
    "z",
    "pitch",
    "vx",
    "vz",
    "pitch_rate",
    "phase",
    "frequency",
    "pitch_offset",
    "pitch_phase",
];

/// One sample of a flight (SI units, the order of [`COLUMNS`]).
pub type Sample = [f64; 11];

/// A flight: one sample per communication point.
#[derive(Debug, Clone, PartialEq)]
pub struct Flight {
    /// The samples, in time order.
    pub samples: Vec<Sample>,
}

/// The state at one wingbeat start and the mean forward speed of the wingbeat it ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WingbeatStart {
    /// Time of the crossing, s.
    pub time: f64,
    /// Body pitch θ_b there, rad.
    pub pitch: f64,
    /// Height Z there, m.
    pub z: f64,
    /// Mean forward speed over the wingbeat that ended here, m/s (none for the first).
    pub mean_speed: Option<f64>,
}

/// How far a flight may stray from its trim at wingbeat starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bands {
    /// The trim's body pitch at ψ = 0, rad.
    pub trim_pitch: f64,
    /// The trim's mean forward speed, m/s.
    pub speed: f64,
    /// Largest |θ_b − θ_b*| at a wingbeat start, rad.
    pub pitch: f64,
    /// Largest |Z| at a wingbeat start, m.
    pub height: f64,
    /// Largest |Ū/U − 1| of a wingbeat's mean speed.
    pub speed_fraction: f64,
}

impl Bands {
    /// The bands about a trim of body pitch `trim_pitch` (rad) at `speed` (m/s):
    /// 2°, 1 cm, 1 %.
    pub fn of_trim(trim_pitch: f64, speed: f64) -> Self {
        Self {
            trim_pitch,
            speed,
            pitch: 2f64.to_radians(),
            height: 0.01,
            speed_fraction: 0.01,
        }
    }

    /// True when the wingbeat start `w` lies within every band.
    pub fn holds(&self, w: &WingbeatStart) -> bool {
        (w.pitch - self.trim_pitch).abs() <= self.pitch
            && w.z.abs() <= self.height
            && w.mean_speed
                .is_none_or(|u| (u / self.speed - 1.0).abs() <= self.speed_fraction)
    }

    /// The largest deviation over `starts` as a fraction of its band: the largest of
    /// |Δθ| / pitch band, |Z| / height band and |Ū/U − 1| / speed band (1 at a band's edge).
    pub fn excursion(&self, starts: &[WingbeatStart]) -> f64 {
        let (p, z, u) = self.worst(starts);
        (p / self.pitch)
            .max(z / self.height)
            .max(u / self.speed_fraction)
    }

    /// The largest deviations over `starts`: (|Δθ| rad, |Z| m, |Ū/U − 1|).
    pub fn worst(&self, starts: &[WingbeatStart]) -> (f64, f64, f64) {
        starts.iter().fold((0.0, 0.0, 0.0), |(p, z, u), w| {
            let du = w.mean_speed.map_or(0.0, |s| (s / self.speed - 1.0).abs());
            (
                f64::max(p, (w.pitch - self.trim_pitch).abs()),
                f64::max(z, w.z.abs()),
                f64::max(u, du),
            )
        })
    }
}

impl Flight {
    /// Reads a flight CSV, refusing a header other than [`COLUMNS`] or a row that is not
    /// 11 finite numbers.
    pub fn read_csv(path: &Path) -> Result<Self, SspError> {
        let bad = |why: String| SspError::Io {
            path: path.display().to_string(),
            source: std::io::Error::new(std::io::ErrorKind::InvalidData, why),
        };
        let text = std::fs::read_to_string(path).map_err(|source| SspError::Io {
            path: path.display().to_string(),
            source,
        })?;
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
        if header != COLUMNS {
            return Err(bad(format!("header {header:?}, expected {COLUMNS:?}")));
        }
        let mut samples = Vec::new();
        for (k, line) in lines.enumerate() {
            let v: Vec<f64> = line
                .split(',')
                .map(|s| s.trim().parse::<f64>())
                .collect::<Result<_, _>>()
                .map_err(|e| bad(format!("row {}: {e}", k + 2)))?;
            let row: Sample = v
                .try_into()
                .map_err(|v: Vec<f64>| bad(format!("row {} has {} columns", k + 2, v.len())))?;
            if !row.iter().all(|x| x.is_finite()) {
                return Err(bad(format!("row {} is not finite", k + 2)));
            }
            samples.push(row);
        }
        Ok(Self { samples })
    }

    /// The wingbeat starts: each place where the phase wraps (falls) between two samples,
    /// with time, pitch, height and X interpolated linearly to the crossing of 2π.
    pub fn wingbeat_starts(&self) -> Vec<WingbeatStart> {
        let mut out: Vec<WingbeatStart> = Vec::new();
        let mut last_x: Option<(f64, f64)> = None;
        for pair in self.samples.windows(2) {
            let (a, b) = (&pair[0], &pair[1]);
            let (pa, pb) = (a[7].rem_euclid(TAU), b[7].rem_euclid(TAU));
            if pb >= pa {
                continue;
            }
            let f = (TAU - pa) / (pb + TAU - pa);
            let at = |i: usize| a[i] + f * (b[i] - a[i]);
            let (time, x) = (at(0), at(1));
            let mean_speed = last_x.map(|(t0, x0)| (x - x0) / (time - t0));
            last_x = Some((time, x));
            out.push(WingbeatStart {
                time,
                pitch: at(3),
                z: at(2),
                mean_speed,
            });
        }
        out
    }

    /// Duration, s.
    pub fn duration(&self) -> f64 {
        match (self.samples.first(), self.samples.last()) {
            (Some(a), Some(b)) => b[0] - a[0],
            _ => 0.0,
        }
    }
}

/// The number of wingbeats after `after` s until every later wingbeat start lies within
/// `bands` (0 when all do from the first); none when the flight ends outside them.
pub fn wingbeats_to_recover(starts: &[WingbeatStart], bands: &Bands, after: f64) -> Option<usize> {
    let later: Vec<&WingbeatStart> = starts.iter().filter(|w| w.time >= after).collect();
    let last_out = later.iter().rposition(|w| !bands.holds(w));
    match last_out {
        None => Some(0),
        Some(k) if k + 1 < later.len() => Some(k + 1),
        Some(_) => None,
    }
}
