//! Evaluates the right-hand side N times, or with `rk4` takes N RK4 steps (for instruction
//! counts under callgrind, which are repeatable whatever else the machine is doing):
//! `valgrind --tool=callgrind target/release/examples/rhs_count 100000 [rk4]`.
use batwing_model::{FlightState, Params, WingBody, WingCommand};
fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(100_000);
    let rk4 = args.next().as_deref() == Some("rk4");
    let model = WingBody::new(Params::default());
    let cmd = WingCommand {
        frequency_hz: 9.0,
        pitch_phase: 0.1,
        pitch_offset: 0.25,
        twist_ratio: 2.0,
        fold_amplitude: 0.7,
    };
    let mut s = FlightState::default();
    s.body.vx = 5.0;
    if rk4 {
        let end = model.integrate_steps(&cmd, &s, 1e-3, n);
        println!("{}", end.body.vx);
        return;
    }
    let mut acc = 0.0;
    for k in 0..n {
        s.wingbeat_phase = k as f64 * 1e-3;
        acc += model.derivative(&cmd, &s)[3];
    }
    println!("{acc}");
}
