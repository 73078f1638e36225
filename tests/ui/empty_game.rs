use gne_macros::game;

game! {}

fn main() {}
