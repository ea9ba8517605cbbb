//! Reference trajectories: step, ramp train (triangle), sinusoid, circle and a
//! CSV of time-stamped postures, each with its exact time derivative (the
//! feedforward ẋ_d of eq. 9, 26, 46, 60).

use std::f64::consts::PI;

/// One scalar signal of time.
#[derive(Clone, Debug, PartialEq)]
pub enum Signal {
    /// Hold this value.
    Const(f64),
    /// `from` before `at`, `to` from then on (derivative 0: a step).
    Step { from: f64, to: f64, at: f64 },
    /// A train of ramps between `lo` and `hi` at `rate` (units/s), starting at
    /// `lo` going up.
    Triangle { lo: f64, hi: f64, rate: f64 },
    /// `offset + amp sin(omega t + phase)`.
    Sine {
        offset: f64,
        amp: f64,
        omega: f64,
        phase: f64,
    },
    /// Piecewise linear through `(t, value)` samples (held outside).
    Table(Vec<(f64, f64)>),
}

impl Signal {
    /// Value and derivative at `t`.
    pub fn at(&self, t: f64) -> (f64, f64) {
        match self {
            Signal::Const(v) => (*v, 0.0),
            Signal::Step { from, to, at } => (if t < *at { *from } else { *to }, 0.0),
            Signal::Triangle { lo, hi, rate } => {
                let span = hi - lo;
                if span <= 0.0 || *rate <= 0.0 {
                    return (*lo, 0.0);
                }
                let period = 2.0 * span / rate;
                let s = t.rem_euclid(period);
                if s * rate <= span {
                    (lo + s * rate, *rate)
                } else {
                    (hi - (s * rate - span), -rate)
                }
            }
            Signal::Sine {
                offset,
                amp,
                omega,
                phase,
            } => {
                let a = omega * t + phase;
                (offset + amp * a.sin(), amp * omega * a.cos())
            }
            Signal::Table(pts) => {
                if pts.is_empty() {
                    return (0.0, 0.0);
                }
                if t <= pts[0].0 {
                    return (pts[0].1, 0.0);
                }
                for w in pts.windows(2) {
                    let ((t0, v0), (t1, v1)) = (w[0], w[1]);
                    if t <= t1 && t1 > t0 {
                        let slope = (v1 - v0) / (t1 - t0);
                        return (v0 + slope * (t - t0), slope);
                    }
                }
                (pts[pts.len() - 1].1, 0.0)
            }
        }
    }

    /// The signal moved by `by` (a value relative to home made absolute).
    pub fn shifted(self, by: f64) -> Signal {
        match self {
            Signal::Const(v) => Signal::Const(v + by),
            Signal::Step { from, to, at } => Signal::Step {
                from: from + by,
                to: to + by,
                at,
            },
            Signal::Triangle { lo, hi, rate } => Signal::Triangle {
                lo: lo + by,
                hi: hi + by,
                rate,
            },
            Signal::Sine {
                offset,
                amp,
                omega,
                phase,
            } => Signal::Sine {
                offset: offset + by,
                amp,
                omega,
                phase,
            },
            Signal::Table(pts) => {
                Signal::Table(pts.into_iter().map(|(t, v)| (t, v + by)).collect())
            }
        }
    }

    /// Whether the signal is smooth (C¹): the tracking error then goes to zero.
    pub fn smooth(&self) -> bool {
        matches!(self, Signal::Const(_) | Signal::Sine { .. })
    }
}

/// A posture reference. Planar: `position = [x, y]`, `angle = φ`. Spatial:
/// `position = [x, y, z]` and the orientation `R_d = Rot(axis, angle(t)) R_0`
/// (ω_d = axis · angle'(t), exact), `R_0` the home orientation.
#[derive(Clone, Debug, PartialEq)]
pub struct Reference {
    pub planar: bool,
    pub position: Vec<Signal>,
    pub angle: Signal,
    pub axis: [f64; 3],
    pub base_rotation: [[f64; 3]; 3],
}

impl Reference {
    /// Hold the given flat pose.
    pub fn hold(planar: bool, pose: &[f64]) -> Reference {
        if planar {
            Reference {
                planar,
                position: vec![Signal::Const(pose[0]), Signal::Const(pose[1])],
                angle: Signal::Const(pose[2]),
                axis: [0.0, 0.0, 1.0],
                base_rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            }
        } else {
            Reference {
                planar,
                position: (0..3).map(|i| Signal::Const(pose[i])).collect(),
                angle: Signal::Const(0.0),
                axis: [0.0, 0.0, 1.0],
                base_rotation: [
                    [pose[3], pose[4], pose[5]],
                    [pose[6], pose[7], pose[8]],
                    [pose[9], pose[10], pose[11]],
                ],
            }
        }
    }

    /// The desired flat pose and twist (all rows) at `t`.
    pub fn at(&self, t: f64) -> (Vec<f64>, Vec<f64>) {
        let pos: Vec<(f64, f64)> = self.position.iter().map(|s| s.at(t)).collect();
        let (a, da) = self.angle.at(t);
        if self.planar {
            (vec![pos[0].0, pos[1].0, a], vec![pos[0].1, pos[1].1, da])
        } else {
            let r = mat_mul(&axis_angle(self.axis, a), &self.base_rotation);
            let mut pose = vec![pos[0].0, pos[1].0, pos[2].0];
            pose.extend(r.iter().flatten());
            let n = norm3(self.axis);
            let w: Vec<f64> = self.axis.iter().map(|c| c / n * da).collect();
            (pose, vec![pos[0].1, pos[1].1, pos[2].1, w[0], w[1], w[2]])
        }
    }

    /// Smooth in every component.
    pub fn smooth(&self) -> bool {
        self.position.iter().all(Signal::smooth) && self.angle.smooth()
    }

    /// Parse `--reference`: `;`-separated items, every value relative to the
    /// given home pose (the reference is home plus the signal):
    /// `COMP=const(v)`, `COMP=step(from,to,at)`, `COMP=triangle(lo,hi,rate)`,
    /// `COMP=sine(offset,amp,omega[,phase])`, `circle(radius,omega[,start])` (x, y
    /// around home, from the angle `start`, default 0), `axis(ax,ay,az)` (spatial rotation
    /// axis; the component `angle` is the rotation about it from home),
    /// `csv:FILE` (rows of offsets from home). Components: planar `x`, `y`, `phi`;
    /// spatial `x`, `y`, `z`, `angle`. Unnamed components hold their home value.
    pub fn parse(spec: &str, planar: bool, home: &[f64]) -> Result<Reference, String> {
        let mut r = Reference::hold(planar, home);
        for item in spec.split(';').map(str::trim).filter(|s| !s.is_empty()) {
            if let Some(path) = item.strip_prefix("csv:") {
                let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
                r = Reference::from_csv(&text, planar, home)?;
                continue;
            }
            if item == "hold" {
                continue;
            }
            if let Some(args) = call(item, "circle")? {
                let (radius, omega, start) = match args.as_slice() {
                    [r, w] => (*r, *w, 0.0),
                    [r, w, a] => (*r, *w, *a),
                    _ => return Err(format!("`{item}`: circle(radius, omega[, start angle])")),
                };
                let (cx, cy) = (home[0], home[1]);
                r.position[0] = Signal::Sine {
                    offset: cx,
                    amp: radius,
                    omega,
                    phase: start + PI / 2.0,
                };
                r.position[1] = Signal::Sine {
                    offset: cy,
                    amp: radius,
                    omega,
                    phase: start,
                };
                continue;
            }
            if let Some(args) = call(item, "axis")? {
                let a = take::<3>(&args, item)?;
                if norm3(a) == 0.0 {
                    return Err(format!("{item}: the axis must not be zero"));
                }
                r.axis = a;
                continue;
            }
            let (comp, f) = item
                .split_once('=')
                .ok_or_else(|| format!("reference item `{item}`: expected COMP=FUNC(...)"))?;
            let signal = parse_signal(f.trim())?;
            let comp = comp.trim();
            match (planar, comp) {
                (true, "x") | (false, "x") => r.position[0] = signal.shifted(home[0]),
                (true, "y") | (false, "y") => r.position[1] = signal.shifted(home[1]),
                (false, "z") => r.position[2] = signal.shifted(home[2]),
                (true, "phi") => r.angle = signal.shifted(home[2]),
                // The rotation about `axis` from home's orientation.
                (false, "angle") => r.angle = signal,
                _ => {
                    return Err(format!(
                        "reference component `{comp}`: expected {}",
                        if planar {
                            "x, y or phi"
                        } else {
                            "x, y, z or angle"
                        }
                    ))
                }
            }
        }
        Ok(r)
    }

    /// A CSV of time-stamped postures relative to home: a header, then rows
    /// `t,x,y,phi` (planar) or `t,x,y,z,angle` (spatial, rotation about the
    /// reference axis from home), each value added to home's; linear
    /// interpolation, held outside.
    pub fn from_csv(text: &str, planar: bool, home: &[f64]) -> Result<Reference, String> {
        let cols = if planar { 4 } else { 5 };
        let mut table: Vec<Vec<(f64, f64)>> = vec![Vec::new(); cols - 1];
        for (n, line) in text.lines().enumerate() {
            let line = line.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let vals: Result<Vec<f64>, _> =
                line.split(',').map(|s| s.trim().parse::<f64>()).collect();
            let Ok(vals) = vals else {
                if n == 0 {
                    continue; // header
                }
                return Err(format!("reference CSV line {}: not numbers", n + 1));
            };
            if vals.len() != cols {
                return Err(format!(
                    "reference CSV line {}: expected {cols} columns",
                    n + 1
                ));
            }
            if let Some(last) = table[0].last() {
                if vals[0] <= last.0 {
                    return Err(format!("reference CSV line {}: time must increase", n + 1));
                }
            }
            for k in 1..cols {
                table[k - 1].push((vals[0], vals[k]));
            }
        }
        if table[0].is_empty() {
            return Err("reference CSV: no rows".into());
        }
        let mut r = Reference::hold(planar, home);
        let angle = Signal::Table(table.pop().unwrap_or_default());
        r.position = table
            .into_iter()
            .zip(home)
            .map(|(t, h)| Signal::Table(t).shifted(*h))
            .collect();
        r.angle = if planar {
            angle.shifted(home[2])
        } else {
            angle
        };
        Ok(r)
    }
}

fn call(item: &str, name: &str) -> Result<Option<Vec<f64>>, String> {
    let Some(rest) = item.strip_prefix(name) else {
        return Ok(None);
    };
    let Some(inner) = rest
        .trim()
        .strip_prefix('(')
        .and_then(|s| s.strip_suffix(')'))
    else {
        return Ok(None);
    };
    inner
        .split(',')
        .map(|s| {
            s.trim()
                .parse::<f64>()
                .map_err(|_| format!("`{item}`: `{}` is not a number", s.trim()))
        })
        .collect::<Result<Vec<_>, _>>()
        .map(Some)
}

fn take<const K: usize>(args: &[f64], item: &str) -> Result<[f64; K], String> {
    args.try_into()
        .map_err(|_| format!("`{item}`: expected {K} arguments"))
}

fn parse_signal(f: &str) -> Result<Signal, String> {
    if let Some(a) = call(f, "const")? {
        let [v] = take::<1>(&a, f)?;
        return Ok(Signal::Const(v));
    }
    if let Some(a) = call(f, "step")? {
        let [from, to, at] = take::<3>(&a, f)?;
        return Ok(Signal::Step { from, to, at });
    }
    if let Some(a) = call(f, "triangle")? {
        let [lo, hi, rate] = take::<3>(&a, f)?;
        if !(hi > lo && rate > 0.0) {
            return Err(format!("`{f}`: needs lo < hi and rate > 0"));
        }
        return Ok(Signal::Triangle { lo, hi, rate });
    }
    if let Some(a) = call(f, "sine")? {
        return match a.as_slice() {
            [offset, amp, omega] => Ok(Signal::Sine {
                offset: *offset,
                amp: *amp,
                omega: *omega,
                phase: 0.0,
            }),
            [offset, amp, omega, phase] => Ok(Signal::Sine {
                offset: *offset,
                amp: *amp,
                omega: *omega,
                phase: *phase,
            }),
            _ => Err(format!("`{f}`: sine(offset, amp, omega[, phase])")),
        };
    }
    if let Ok(v) = f.parse::<f64>() {
        return Ok(Signal::Const(v));
    }
    Err(format!(
        "`{f}`: expected const(v), step(from,to,at), triangle(lo,hi,rate) or sine(offset,amp,omega[,phase])"
    ))
}

fn norm3(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// Rotation about `axis` (any length) by `angle` (Rodrigues).
pub fn axis_angle(axis: [f64; 3], angle: f64) -> [[f64; 3]; 3] {
    let n = norm3(axis);
    let [x, y, z] = [axis[0] / n, axis[1] / n, axis[2] / n];
    let (s, c) = angle.sin_cos();
    let t = 1.0 - c;
    [
        [t * x * x + c, t * x * y - s * z, t * x * z + s * y],
        [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
        [t * x * z - s * y, t * y * z + s * x, t * z * z + c],
    ]
}

pub fn mat_mul(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut m = [[0.0; 3]; 3];
    for (row, ai) in m.iter_mut().zip(a) {
        for (j, e) in row.iter_mut().enumerate() {
            *e = (0..3).map(|k| ai[k] * b[k][j]).sum();
        }
    }
    m
}
