// Prints generated scenarios of the property streams (tests/common/generator.rs):
//   case I [SEED]               scenario I of the main stream
//   case list COUNT SEED SMALL  COUNT scenarios, one JSON text a line: the
//                               main stream's first ones with at most 60 modes
//                               and 5001 samples when SMALL is 1, then a fifth
//                               as many of the feedback stream (the Python
//                               package's parity test reads them)
#[path = "../tests/common/generator.rs"]
mod generator;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) == Some("list") {
        let count: u64 = args[1].parse().expect("COUNT");
        let seed: u64 = args[2].parse().expect("SEED");
        let small = args.get(3).is_some_and(|s| s == "1");
        let (mut printed, mut i) = (0, 0);
        while printed < count {
            let text = generator::scenario(seed, i);
            i += 1;
            let value: serde_json::Value = serde_json::from_str(&text).expect("generated JSON");
            let fits = value["modes"].as_u64().is_none_or(|n| n <= 60) && value["simulation"]["samples"].as_u64().is_none_or(|k| k <= 5001);
            if !small || fits {
                println!("{text}");
                printed += 1;
            }
        }
        for i in 0..count / 5 {
            println!("{}", generator::feedback_scenario(seed, i));
        }
        return;
    }
    let i: u64 = args[0].parse().expect("I");
    let seed: u64 = args.get(1).map_or(20261214, |s| s.parse().expect("SEED"));
    println!("{}", generator::scenario(seed, i));
}
