//! A local controller: sends motor and servo requests to a running bridge over iceoryx2
//! (zero-copy, same machine) and prints what became of them from the bridge's command
//! stream. The bridge validates each request as the rig would and forwards it over Zenoh.
//!
//! ```sh
//! batwing rig sim --id rig1 &  batwing bridge run --id rig1 --duration 60 &
//! cargo run -p batwing-local --example local_controller -- rig1
//! ```

use std::time::{Duration, Instant};

use batwing_local::{self as local, leaf, LocalCommand, Names};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let id = args.next().unwrap_or_else(|| "rig1".into());
    let prefix = args.next().unwrap_or_else(|| local::DEFAULT_PREFIX.into());
    let names = Names::new(&prefix, &id);
    let mut controller = local::Controller::new(&names)?;
    let node = local::node::<local::Ipc>(&format!("local-controller-{}", std::process::id()))?;
    let commands = local::subscriber::<local::Ipc, LocalCommand>(
        &node,
        &names,
        leaf::COMMANDS,
        local::EVENT_BUFFER,
    )?;

    // Sweep the flapping frequency 6 → 9 Hz, then ask for one out-of-range frequency.
    let plan = [6.0, 7.0, 8.0, 9.0, 30.0];
    for hz in plan {
        controller.servo(0.26, 0.5, 0.05, 2.0)?;
        let (seq, delivered) = controller.motor(hz, 20.0, false)?;
        println!("asked for {hz} Hz (request #{seq}, {delivered} bridge(s) listening)");
        let until = Instant::now() + Duration::from_millis(500);
        while Instant::now() < until {
            while let Some(s) = commands.receive()? {
                let c = s.payload();
                if c.source == local::Source::Local.code() && c.request_seq == seq {
                    let what = if c.outcome == local::Outcome::Sent.code() {
                        "sent to the rig".to_string()
                    } else {
                        format!("refused: {}", c.reason.text())
                    };
                    println!("  request #{seq}: {what} (wire seq {})", c.wire_seq);
                }
            }
            std::thread::sleep(Duration::from_millis(10));
        }
    }
    Ok(())
}
