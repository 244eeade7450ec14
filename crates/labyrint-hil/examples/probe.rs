//! Development probe: how fast simavr runs the firmware with and without the links.
use avr_tester::AvrTester;
fn main() {
    let elf = std::path::Path::new("firmware/target/avr-none/release/labyrint-firmware.elf");
    let mut avr = AvrTester::atmega1284p().with_clock_of_20_mhz().load(elf);
    let t = std::time::Instant::now();
    avr.run_for_ms(200);
    println!("200 ms idle: {:?}", t.elapsed());
    let t = std::time::Instant::now();
    let f = labyrint_core::SensorFrame::default();
    for _ in 0..10 {
        avr.uart1().write(f.to_bytes());
        avr.run_for_ms(20);
    }
    println!("10 x 20 ms with frames: {:?}", t.elapsed());
    let t = std::time::Instant::now();
    for _ in 0..10 {
        avr.uart1().write(f.to_bytes());
        avr.run_for_ms(20);
        let _ = avr.uart0().read::<Vec<u8>>();
    }
    println!("10 x 20 ms with frames and reads: {:?}", t.elapsed());
}
