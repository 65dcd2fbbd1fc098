//! `batwing`: the command line of the BatWing tool set. Thin: it parses arguments and
//! calls into the crates.

fn main() {
    eprintln!("batwing: the command line is being assembled");
    std::process::exit(1);
}
