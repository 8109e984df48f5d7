//! Solves the wrist and the slider forward and back, and prints what it found.
#![forbid(unsafe_code)]

use dh_example::{Slider, SliderParams, Wrist, WristParams};

fn main() {
    let p = WristParams::default();
    let q = [0.4, 1.2, -0.3];
    let active = Wrist::actives(&q, &p);
    println!("wrist actives {:?} ({:?})", active, Wrist::ACTIVE);
    for (k, b) in Wrist::forward(&active, &p).iter().enumerate() {
        println!("  forward branch {k}: {b:?}");
    }
    let pose = Wrist::transform(&q, &p);
    for (k, b) in Wrist::inverse(&pose, &p).iter().enumerate() {
        println!("  inverse branch {k}: {b:?}");
    }
    let ps = SliderParams::default();
    let qs = [0.3, -0.2, 40.0];
    let a = Slider::actives(&qs, &ps);
    println!("slider actives {a:?}; det J_s = {}", Slider::DET_JS_TEXT);
    let solved = Slider::forward(&a, &ps)
        .iter()
        .filter(|b| b.solved().is_some())
        .count();
    println!("  {solved} forward solutions");
}
