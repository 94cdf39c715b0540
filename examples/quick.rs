use beam_observer::{beam::Beam, spectrum::eigenvalues, modes::modes};
fn main() {
    let b = Beam::paper();
    let ev = eigenvalues(&b, 80);
    let reference = [767.132573719425, 6532.846209805488, 15231.117935172424, 40392.54285398035, 96946.69753431003, 194805.0270574044];
    for (e, r) in ev.iter().zip(reference) { println!("{:.15} {:.3e} {:?}", e.lambda, (e.lambda - r)/r, e.kind); }
    let ms = modes(&b, &ev);
    for m in ms.iter().take(6) { println!("W(l0)={} W'(0)={}", m.w(b.l0), m.shape(0.0).dw); }
    println!("{:?}", ev[74]);
}
