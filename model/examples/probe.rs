use batwing_model::trim::*;
use batwing_model::*;
use std::time::Instant;
fn main() { tracing_subscriber::fmt().with_env_filter(tracing_subscriber::EnvFilter::from_default_env()).with_writer(std::io::stderr).init();
    let args: Vec<f64> = std::env::args().skip(1).map(|a| a.parse().unwrap()).collect();
    let (u, xi, fold) = (args[0], args[1], args[2]);
    let mut p = Params::default();
    if args.len() > 3 { p.steps_per_wingbeat = args[3] as usize; }
    let model = WingBody::new(p.clone());
    let case = TrimCase::level(u, xi, fold.to_radians());
    let opts = TrimOptions::default();
    for s in &opts.starts {
        let t = Instant::now();
        let o = periodic_orbit(&model, &case, s, &opts).unwrap();
        println!("start {:.0}: {:?} {:?}", s.pitch_phase.to_degrees(), o.map(|o| (o.command.frequency_hz, o.command.pitch_offset.to_degrees(), o.frequency_tangent, o.residual)), t.elapsed());
    }
    let t = Instant::now();
    let r = trim_with(&model, &case, &opts, &[]).unwrap();
    let o = r.orbit.as_ref().unwrap();
    println!("trim {:?} f={:.12} phase={:.4} off={:.4} res={:e} starts {}/{} branches {} {:?}", t.elapsed(), o.command.frequency_hz, o.command.pitch_phase.to_degrees(), o.command.pitch_offset.to_degrees(), o.residual, r.starts_converged, r.starts, r.branches, r.stop_reason);
    println!("{:?}", o.nodes);
}
