// Prints generated scenario i of the property stream (tests/common/generator.rs).
#[path = "../tests/common/generator.rs"]
mod generator;
fn main() {
    let i: u64 = std::env::args().nth(1).unwrap().parse().unwrap();
    let seed: u64 = std::env::args().nth(2).map_or(20261214, |s| s.parse().unwrap());
    println!("{}", generator::scenario(seed, i));
}
