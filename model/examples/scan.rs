use batwing_model::trim::*;
use batwing_model::*;
fn main() {
    let args: Vec<f64> = std::env::args().skip(1).map(|a| a.parse().unwrap()).collect();
    let (u, xi, fold) = (args[0], args[1], args[2]);
    let p = Params::default();
    let model = WingBody::new(p.clone());
    let case = TrimCase::level(u, xi, fold.to_radians());
    let opts = TrimOptions::default();
    for ph in (0..36).map(|k| k as f64 * 10.0) {
      for off in [0.0, 10.0, 25.0] {
        for f in [4.0, 8.0, 14.0] {
        let s = TrimStart { pitch_phase: ph.to_radians(), pitch_offset: f64::to_radians(off), frequency_hz: f, body_pitch: 0.0 };
        if let Some(o) = periodic_orbit(&model, &case, &s, &opts).unwrap() {
            println!("ph {ph:5.0} off0 {off:4.0} f0 {f:4.0} -> f {:8.4} off {:7.3} slope {:9.4} th0 {:7.3}", o.command.frequency_hz, o.command.pitch_offset.to_degrees(), o.frequency_tangent, o.nodes[0][0].to_degrees());
        }
      }}
    }
}
