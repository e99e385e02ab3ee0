//! The part of a long free-decay record that rings: a logger left running
//! for minutes around one pluck holds seconds of decay in minutes of
//! quiet, and a fit over all of it would weigh the quiet as much as the
//! ringing. The strongest ringing is kept, from its largest excursion until
//! its envelope sinks into the record's noise floor. A record that rings
//! through most of its length is used whole, but for a quiet lead before
//! the pluck.

/// The envelope is the RMS over blocks of this long (s).
const BLOCK_S: f64 = 0.05;

/// The ringing ends where the envelope falls under this many times the
/// noise floor: the smaller of the median over blocks of the
/// sample-to-sample difference's RMS over √2 (which white noise sets and a
/// slow ringing hardly moves) and the quietest tenth of the blocks' RMS.
const END_OVER_FLOOR: f64 = 3.0;

/// The strongest block must stand this far over the noise floor for a
/// ringing to be looked for.
const MIN_PEAK_OVER_FLOOR: f64 = 10.0;

/// The ringing is cut out only where it is shorter than this share of the
/// record: a record that rings throughout is used whole.
const MAX_SHARE: f64 = 0.5;

/// A quiet lead before the pluck is left out of a record that rings
/// through the rest when it is this many blocks long at least…
const MIN_LEAD_BLOCKS: usize = 4;
/// …and none of its blocks reaches this share of the loudest block's RMS.
const LEAD_SHARE: f64 = 0.1;

/// The samples `from..to` of `y` that ring, and what was done in words;
/// None when the record rings throughout (or is too short to tell).
pub fn ringing(y: &[f64], t0_s: f64, rate_hz: f64) -> Option<(usize, usize, String)> {
    let n = y.len();
    let block = ((BLOCK_S * rate_hz).round() as usize).max(8);
    if n < 40 * block {
        return None;
    }
    let mean = y.iter().sum::<f64>() / n as f64;
    let rms: Vec<f64> = y
        .chunks(block)
        .map(|c| (c.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / c.len() as f64).sqrt())
        .collect();
    let diff_rms: Vec<f64> = y
        .chunks(block)
        .map(|c| {
            let s: f64 = c.windows(2).map(|w| (w[1] - w[0]).powi(2)).sum();
            (s / (2.0 * (c.len() - 1).max(1) as f64)).sqrt()
        })
        .collect();
    // the smaller of two estimates: the differences' (a slow mode ringing
    // throughout hardly moves it) and the quietest blocks' (a mode near a
    // low sample rate moves the differences, never the quiet blocks)
    let mut sorted = rms.clone();
    sorted.sort_by(f64::total_cmp);
    let quiet = sorted[sorted.len() / 10];
    let floor = super::spectrum::median(diff_rms)
        .min(quiet)
        .max(f64::MIN_POSITIVE);
    // a ringing stands well over the floor; noise alone never does
    if rms.iter().copied().fold(0.0, f64::max) < MIN_PEAK_OVER_FLOOR * floor {
        return None;
    }
    let (from, _) = y
        .iter()
        .enumerate()
        .max_by(|a, b| (a.1 - mean).abs().total_cmp(&(b.1 - mean).abs()))?;
    let end_block = (from / block..rms.len())
        .find(|&b| rms[b] < END_OVER_FLOOR * floor)
        .unwrap_or(rms.len());
    // a few blocks past it: the fit sees the decay reach the floor
    let to = ((end_block + 4) * block).min(n);
    let at = |k: usize| t0_s + k as f64 / rate_hz;
    if (to - from) as f64 >= MAX_SHARE * n as f64 {
        // it rings through most of the record, but a quiet lead before the
        // pluck (a phone started, then the ruler plucked) is still no decay
        let lead = &rms[..from / block];
        let loudest = rms.iter().copied().fold(0.0, f64::max);
        let quiet_lead =
            lead.len() >= MIN_LEAD_BLOCKS && lead.iter().all(|r| *r < LEAD_SHARE * loudest);
        return quiet_lead.then(|| {
            (
                from,
                n,
                format!(
                    "{:.3} to {:.3} s, from the largest excursion (the pluck): the quiet {:.1} s before it are left out",
                    at(from),
                    at(n - 1),
                    from as f64 / rate_hz
                ),
            )
        });
    }
    Some((
        from,
        to,
        format!(
            "{:.3} to {:.3} s, the ringing: from the largest excursion until its envelope falls to {END_OVER_FLOOR}× the record's floor; the other {:.1} s of the {:.1} s record are left out",
            at(from),
            at(to - 1),
            (n - (to - from)) as f64 / rate_hz,
            n as f64 / rate_hz
        ),
    ))
}
