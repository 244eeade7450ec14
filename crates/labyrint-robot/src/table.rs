//! The IR tables: the sensor module's linearisation, 33 `[adc, mm]` pairs at ADC 0, 32, ...,
//! 1024 (the breakpoints of `labyrint_core::control::sensor`'s lookup), the distance falling
//! as the reading rises. Checked, looked up the way the sensor module does, and inverted
//! (the distance a reading stands for, back to the reading) for a simulated unit whose
//! description gives no curve.

use crate::Description;

/// The table's ADC breakpoints: 0, 32, ..., 1024.
pub const BREAKPOINTS: [u32; 33] = {
    let mut b = [0u32; 33];
    let mut i = 0;
    while i < 33 {
        b[i] = 32 * i as u32;
        i += 1;
    }
    b
};

/// Whether `pairs` is a table the sensor module can use: 33 pairs at the breakpoints, the
/// distance never rising with the reading, within `0..=max_mm`, and falling somewhere.
///
/// # Errors
///
/// What is wrong, naming the first pair that breaks it (1-based).
pub fn check(pairs: &[[u32; 2]], max_mm: u16) -> Result<(), String> {
    if pairs.len() != BREAKPOINTS.len() {
        return Err(format!(
            "{} pairs: the sensor module's table has 33, [adc, mm] at adc 0, 32, ..., 1024",
            pairs.len()
        ));
    }
    for (i, (p, adc)) in pairs.iter().zip(BREAKPOINTS).enumerate() {
        if p[0] != adc {
            return Err(format!("pair {}: adc {} where {adc} belongs", i + 1, p[0]));
        }
        if p[1] > max_mm as u32 {
            return Err(format!(
                "pair {}: {} mm is beyond the sensor's {max_mm} mm",
                i + 1,
                p[1]
            ));
        }
        if i > 0 && p[1] > pairs[i - 1][1] {
            return Err(format!(
                "pair {}: {} mm after {} mm: the distance must not rise with the reading",
                i + 1,
                p[1],
                pairs[i - 1][1]
            ));
        }
    }
    if pairs[0][1] == pairs[32][1] {
        return Err("the table is flat: every reading gives the same distance".into());
    }
    Ok(())
}

/// A checked table's distances at the breakpoints (anything else gives the nearest it can:
/// see [`check`]).
pub fn breakpoints(pairs: &[[u32; 2]]) -> [u16; 33] {
    let mut t = [0u16; 33];
    for (i, v) in t.iter_mut().enumerate() {
        *v = pairs.get(i).map_or(0, |p| p[1].min(u16::MAX as u32) as u16);
    }
    t
}

/// The table as `[adc, mm]` pairs.
pub fn pairs(t: &[u16; 33]) -> Vec<[u32; 2]> {
    BREAKPOINTS
        .iter()
        .zip(t)
        .map(|(&a, &mm)| [a, mm as u32])
        .collect()
}

/// The distance for reading `adc`, mm: the sensor module's lookup (the core's own).
pub use labyrint_core::control::sensor::lookup;

/// The reading (as a real ADC value, 0 to 1023) that the table turns into `mm`: the
/// inverse of [`lookup`] on the table's falling part. Nearer than the table's nearest
/// distance reads full scale, farther than its farthest reads 0.
pub fn inverse(t: &[u16; 33], mm: f64) -> f64 {
    for i in 0..32 {
        let (a, b) = (t[i] as f64, t[i + 1] as f64);
        if a > b && mm <= a && mm >= b {
            let f = (a - mm) / (a - b);
            return ((i as f64 + f) * 32.0).min(1023.0);
        }
    }
    if mm >= t[0] as f64 {
        0.0
    } else {
        1023.0
    }
}

/// The description as TOML, tables one pair a line.
pub fn pretty(d: &Description) -> String {
    let mut out = String::new();
    let q = |s: &str| toml::Value::String(s.into()).to_string();
    out.push_str(&format!("name = {}\n\n", q(&d.name)));
    let b = &d.body;
    out.push_str(&format!(
        "[body]\nlength_mm = {}\nwidth_mm = {}\ntrack_mm = {}\ngrip_permille = {}\n\n",
        b.length_mm, b.width_mm, b.track_mm, b.grip_permille
    ));
    out.push_str(&format!(
        "[encoders]\num_per_tick = {}\n\n",
        d.encoders.um_per_tick
    ));
    let m = &d.motors;
    out.push_str(&format!(
        "[motors]\ntop_speed_mm_s = {}\ntime_constant_ms = {}\ndead_duty = {}\n\n",
        m.top_speed_mm_s, m.time_constant_ms, m.dead_duty
    ));
    let s = &d.sensors.side;
    out.push_str(&format!(
        "[sensors.side]\nspacing_mm = {}\noffset_mm = {}\n",
        s.spacing_mm, s.offset_mm
    ));
    let ir = |out: &mut String, curve: &Option<crate::Curve>, table: &[[u32; 2]]| {
        if let Some(c) = curve {
            out.push_str(&format!(
                "curve = {{ k_mv_mm = {:?}, c_mm = {:?} }}\n",
                c.k_mv_mm, c.c_mm
            ));
        }
        out.push_str("table = [\n");
        for p in table {
            out.push_str(&format!("    [{}, {}],\n", p[0], p[1]));
        }
        out.push_str("]\n\n");
    };
    ir(&mut out, &s.curve, &s.table);
    out.push_str("[sensors.front]\n");
    ir(&mut out, &d.sensors.front.curve, &d.sensors.front.table);
    let c = &d.control;
    out.push_str(&format!(
        "[control]\nkp = {}\nkd = {}\nspeed_mm_s = {}\n{}{}accel_mm_s2 = {}\nbrake_mm_s2 = {}\njunction_mm_s = {}\nturn_duty = {}\nheading_gain = {}\n\n",
        c.kp,
        c.kd,
        c.speed_mm_s,
        c.run_speed_mm_s
            .map_or(String::new(), |v| format!("run_speed_mm_s = {v}\n")),
        c.arc_turns
            .map_or(String::new(), |v| format!("arc_turns = {v}\n")),
        c.accel_mm_s2,
        c.brake_mm_s2,
        c.junction_mm_s,
        c.turn_duty,
        c.heading_gain
    ));
    out.push_str(&format!(
        "[link]\npc_baud = {}\nsensor_baud = {}\n",
        d.link.pc_baud, d.link.sensor_baud
    ));
    out
}
