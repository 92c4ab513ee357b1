//! Gaussian noise for the sensor models: a seeded stream of standard normal draws.
//!
//! Sensors draw tens of thousands of normals per tick with a thousand robots, so this uses
//! Marsaglia and Tsang's ziggurat (Doornik's ZIGNOR variant: one 64-bit draw and one table
//! comparison in 98.8 % of cases) instead of Box–Muller. The tables are constants and the
//! rare slow paths use `libm`, whose results are the same on every platform, so a seed gives
//! the same noise everywhere.

use rand::Rng;
use rand_pcg::Pcg64;

/// Number of ziggurat layers.
const LAYERS: usize = 128;
/// Start of the tail, for 128 layers.
const TAIL_START: f64 = 3.442_619_855_899;
/// Area of each layer, for 128 layers (the V the frozen tables below were generated with).
#[cfg(test)]
const LAYER_AREA: f64 = 9.912_563_035_262_17e-3;

/// Layer edges `x[i]` (x[0] is the bottom layer's width V / f(R), x[1] = R, x[128] = 0),
/// and the ratios `x[i+1] / x[i]`, computed by Doornik's recurrence
/// x[i] = sqrt(-2 ln(V / x[i-1] + f(x[i-1]))) with f(x) = exp(-x²/2).
// Generated once (see the comment above) and frozen as bit patterns, so every platform
// samples from exactly the same ziggurat.
const LAYER_X_BITS: [u64; LAYERS + 1] = [
    0x400db4668fe7e4a4,
    0x400b8a7c476d2be8,
    0x4009c8e0c7c8098f,
    0x4008aa73e440ffbc,
    0x4007d45eb36eb842,
    0x4007279dd4ac3f9d,
    0x400695c2be68edc9,
    0x400616dff7c8f54a,
    0x4005a61edf7e8f32,
    0x40054052012a04a4,
    0x4004e3456b0e3a1b,
    0x40048d61806d6010,
    0x40043d75b60bca1d,
    0x4003f29848d3b416,
    0x4003ac11b8e206d6,
    0x4003694f3a3740d9,
    0x400329d9725e32f7,
    0x4002ed4df8099571,
    0x4002b35aa5ebee3e,
    0x40027bba2b5dbc92,
    0x400246317a6b53c0,
    0x4002128dd36bdf09,
    0x4001e0a342cf08f6,
    0x4001b04b731f6bcc,
    0x40018164be0c1c39,
    0x400153d16d45743d,
    0x40012777201834f3,
    0x4000fc3e4d95f278,
    0x4000d211dd28b00f,
    0x4000a8ded0ec371a,
    0x40008093fe3e40e1,
    0x40005921d1c4d769,
    0x4000327a1cc4cf5e,
    0x40000c8fea1720d4,
    0x3fffceaeb2ca5f17,
    0x3fff858aff31cbf0,
    0x3fff3da097460823,
    0x3ffef6dcddc7d392,
    0x3ffeb12e91486bbc,
    0x3ffe6c85a849b015,
    0x3ffe28d331c6723c,
    0x3ffde609397e09b9,
    0x3ffda41aaf79a344,
    0x3ffd62fb52580b86,
    0x3ffd229f9bfeefdb,
    0x3ffce2fcb05f8c34,
    0x3ffca4084e091e34,
    0x3ffc65b8c04dbac2,
    0x3ffc2804d2c6b16f,
    0x3ffbeae3c60cd0e4,
    0x3ffbae4d457ee119,
    0x3ffb72395df5b73b,
    0x3ffb36a075498d64,
    0x3ffafb7b428fe7a1,
    0x3ffac0c2c6fc6382,
    0x3ffa867047516e4f,
    0x3ffa4c7d45d01a31,
    0x3ffa12e37c983369,
    0x3ff9d99cd86b58b4,
    0x3ff9a0a373c73f21,
    0x3ff967f1924c7b06,
    0x3ff92f819c682bf5,
    0x3ff8f74e1b37c6b8,
    0x3ff8bf51b49ef337,
    0x3ff88787278810a6,
    0x3ff84fe9484873b9,
    0x3ff81872fd21db73,
    0x3ff7e11f3adaeb92,
    0x3ff7a9e90168b8ee,
    0x3ff772cb58a39dd6,
    0x3ff73bc14d01a2c9,
    0x3ff704c5ec50cb81,
    0x3ff6cdd4426b88a5,
    0x3ff696e755e16b84,
    0x3ff65ffa248e016d,
    0x3ff62907a0176ebf,
    0x3ff5f20aaa4dfc1a,
    0x3ff5bafe11654817,
    0x3ff583dc8bff3219,
    0x3ff54ca0b4ffd349,
    0x3ff515450720f455,
    0x3ff4ddc3d83a5b84,
    0x3ff4a617543306cc,
    0x3ff46e39778de063,
    0x3ff436240982ad9d,
    0x3ff3fdd09591d2a4,
    0x3ff3c538647ef792,
    0x3ff38c54749b9033,
    0x3ff3531d7146a43e,
    0x3ff3198ba982d911,
    0x3ff2df97057e7efb,
    0x3ff2a536fae30e33,
    0x3ff26a627fb9d120,
    0x3ff22f0ffbaa1e55,
    0x3ff1f335374a10f8,
    0x3ff1b6c7492c9735,
    0x3ff179ba80463fec,
    0x3ff13c024b2c7ec6,
    0x3ff0fd911b97f236,
    0x3ff0be58456ff4ae,
    0x3ff07e47d87a40f6,
    0x3ff03d4e7391c5b7,
    0x3feff6b21fffe31a,
    0x3fef70a5866c8f46,
    0x3feee848e956826f,
    0x3fee5d6909f51b6a,
    0x3fedcfccc51c59f0,
    0x3fed3f340dda611c,
    0x3fecab56ac6a38d3,
    0x3fec13e2b014e85c,
    0x3feb787a7c516f3b,
    0x3fead8b2506a137c,
    0x3fea340d1baf5b18,
    0x3fe989f85c753b2c,
    0x3fe8d9c6a9d35e3d,
    0x3fe822a858af0e7d,
    0x3fe763a1600eec74,
    0x3fe69b7b213f3f69,
    0x3fe5c8afdbf0217b,
    0x3fe4e94c08c0bab7,
    0x3fe3fabee1911cd7,
    0x3fe2f98d6bb4f41f,
    0x3fe1e0ce6b5969b3,
    0x3fe0a936da5e55ad,
    0x3fde8e576e43fbef,
    0x3fdb4c8fece48e83,
    0x3fd73949184db9df,
    0x3fd16db47e193e1a,
    0x0000000000000000,
];
const LAYER_RATIO_BITS: [u64; LAYERS] = [
    0x3fedab48848d3c16,
    0x3fedf5993967d2a6,
    0x3fee9c885d9a666b,
    0x3feeea42f70ceeac,
    0x3fef1803c6a0781b,
    0x3fef366d2afaee48,
    0x3fef4c3825de9f38,
    0x3fef5ca83ef26e1f,
    0x3fef69868793c530,
    0x3fef73e31c89895d,
    0x3fef7c6a977e305f,
    0x3fef838ffd4ec0ea,
    0x3fef89a30bcaa7bb,
    0x3fef8edcde8cde13,
    0x3fef93677b627e76,
    0x3fef97628687c107,
    0x3fef9ae64ccb1f64,
    0x3fef9e05ca2efdc3,
    0x3fefa0d00cfbb6cd,
    0x3fefa3512e9cb952,
    0x3fefa59305b35722,
    0x3fefa79da7e004a6,
    0x3fefa977c9ec13d6,
    0x3fefab27081a26dc,
    0x3fefacb01d4366f8,
    0x3fefae170d5cadc4,
    0x3fefaf5f46a24900,
    0x3fefb08bbbbc73bc,
    0x3fefb19ef88b6409,
    0x3fefb29b32d77103,
    0x3fefb38257d095ff,
    0x3fefb456170e2019,
    0x3fefb517eb94bd58,
    0x3fefb5c92349c858,
    0x3fefb66ae52354db,
    0x3fefb6fe3652f8b4,
    0x3fefb783fe9c00d0,
    0x3fefb7fd0bfb9735,
    0x3fefb86a15c1886f,
    0x3fefb8cbbf324034,
    0x3fefb92299c5d1e0,
    0x3fefb96f271420e9,
    0x3fefb9b1da7b43fc,
    0x3fefb9eb1a8ade0c,
    0x3fefba1b423d4107,
    0x3fefba42a205a48c,
    0x3fefba6180b97b60,
    0x3fefba781c59edc5,
    0x3fefba86aac1a8c1,
    0x3fefba8d5a3a81cb,
    0x3fefba8c51fddb9d,
    0x3fefba83b2a23e8e,
    0x3fefba7396782fc8,
    0x3fefba5c11d7fba4,
    0x3fefba3d3361dd1b,
    0x3fefba170431ac58,
    0x3fefb9e9880706ab,
    0x3fefb9b4bd62b198,
    0x3fefb9789d99cec9,
    0x3fefb9351cdf4f98,
    0x3fefb8ea2a43f27a,
    0x3fefb897afacf29c,
    0x3fefb83d91c1719a,
    0x3fefb7dbafce8335,
    0x3fefb771e3a1a365,
    0x3fefb70001593e79,
    0x3fefb685d72ad163,
    0x3fefb6032d1e0430,
    0x3fefb577c4bbfa39,
    0x3fefb4e358b1e8d0,
    0x3fefb4459c65d655,
    0x3fefb39e3b7c2e55,
    0x3fefb2ecd94c9ba2,
    0x3fefb23110445454,
    0x3fefb16a7133b4f5,
    0x3fefb0988284ac3d,
    0x3fefafbabf570e44,
    0x3fefaed0967f6925,
    0x3fefadd96964622e,
    0x3fefacd48ab5f4e1,
    0x3fefabc13cf91f8f,
    0x3fefaa9eb0e19351,
    0x3fefa96c0371d81c,
    0x3fefa8283bd8f44d,
    0x3fefa6d24902fe33,
    0x3fefa568fecff9b9,
    0x3fefa3eb12e1f177,
    0x3fefa25718f03b34,
    0x3fefa0ab7e8a2982,
    0x3fef9ee6862ee1b5,
    0x3fef9d06419a6a63,
    0x3fef9b088b20ff67,
    0x3fef98eafde8e73b,
    0x3fef96aaecc7e5e7,
    0x3fef9445577b49f4,
    0x3fef91b6dddf8427,
    0x3fef8efbb0b5013f,
    0x3fef8c0f7f61e36f,
    0x3fef88ed61f8e779,
    0x3fef858fbe99f8ad,
    0x3fef81f028fc2ae1,
    0x3fef7e073a948fe3,
    0x3fef79cc61506b24,
    0x3fef7535a22e3d3f,
    0x3fef70374c1451ab,
    0x3fef6ac395f78bd5,
    0x3fef64ca218dbb22,
    0x3fef5e37591f6ccf,
    0x3fef56f39b2b0507,
    0x3fef4ee220c30440,
    0x3fef45df82cd25b9,
    0x3fef3bbfb4b67d62,
    0x3fef304b35b5d591,
    0x3fef233b16d764da,
    0x3fef143339d7d788,
    0x3fef02b9c88c7353,
    0x3feeee2a3186b515,
    0x3feed5a0a98bc7cd,
    0x3feeb7d8a7ccd9ed,
    0x3fee92f39746c228,
    0x3fee641170f50caf,
    0x3fee26896f5fbf47,
    0x3fedd2487adcb4e3,
    0x3fed58014742e544,
    0x3fec96d1a883d306,
    0x3feb3911e9b8053e,
    0x3fe803c6d4f93b49,
    0x0000000000000000,
];

#[inline]
fn layer_x(i: usize) -> f64 {
    f64::from_bits(LAYER_X_BITS[i])
}

#[inline]
fn layer_ratio(i: usize) -> f64 {
    f64::from_bits(LAYER_RATIO_BITS[i])
}

/// A uniform draw in the open interval (0, 1), from the top 53 bits.
fn open_unit(rng: &mut Pcg64) -> f64 {
    ((rng.next_u64() >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
}

/// A standard normal draw.
pub fn standard_normal(rng: &mut Pcg64) -> f64 {
    loop {
        let bits = rng.next_u64();
        // The top 53 bits give u in (-1, 1); the independent low 7 bits pick the layer.
        let u = 2.0 * (((bits >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)) - 1.0;
        let i = (bits & 0x7F) as usize;
        if u.abs() < layer_ratio(i) {
            return u * layer_x(i);
        }
        if i == 0 {
            return tail(rng, u < 0.0);
        }
        let (xi, xj) = (layer_x(i), layer_x(i + 1));
        let x = u * xi;
        let f0 = libm::exp(-0.5 * (xi * xi - x * x));
        let f1 = libm::exp(-0.5 * (xj * xj - x * x));
        if f1 + open_unit(rng) * (f0 - f1) < 1.0 {
            return x;
        }
    }
}

/// A draw from the normal tail beyond `TAIL_START` (Marsaglia's method).
fn tail(rng: &mut Pcg64, negative: bool) -> f64 {
    loop {
        let x = libm::log(open_unit(rng)) / TAIL_START;
        let y = libm::log(open_unit(rng));
        if -2.0 * y >= x * x {
            return if negative {
                x - TAIL_START
            } else {
                TAIL_START - x
            };
        }
    }
}

/// A normal draw with mean 0 and standard deviation `std`; no draw at all when `std` is 0,
/// so a noiseless sensor leaves its stream untouched.
pub fn gaussian(rng: &mut Pcg64, std: f64) -> f64 {
    if std > 0.0 {
        std * standard_normal(rng)
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::{Purpose, stream};

    #[test]
    fn moments_and_tails_are_those_of_a_standard_normal() {
        let mut rng = stream(7, Purpose::Sonar, 3);
        let n = 400_000;
        let (mut sum, mut sum2, mut sum4) = (0.0, 0.0, 0.0);
        let (mut beyond1, mut beyond2, mut beyond3) = (0usize, 0usize, 0usize);
        for _ in 0..n {
            let x = standard_normal(&mut rng);
            sum += x;
            sum2 += x * x;
            sum4 += x * x * x * x;
            beyond1 += usize::from(x.abs() > 1.0);
            beyond2 += usize::from(x.abs() > 2.0);
            beyond3 += usize::from(x.abs() > 3.0);
        }
        let nf = n as f64;
        let mean = sum / nf;
        let var = sum2 / nf - mean * mean;
        let kurtosis = sum4 / nf / (var * var);
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((var - 1.0).abs() < 0.01, "variance {var}");
        assert!((kurtosis - 3.0).abs() < 0.05, "kurtosis {kurtosis}");
        // Two-sided tail masses of N(0, 1): 0.3173, 0.0455, 0.0027.
        let p1 = beyond1 as f64 / nf;
        let p2 = beyond2 as f64 / nf;
        let p3 = beyond3 as f64 / nf;
        assert!((p1 - 0.3173).abs() < 0.004, "P(|x|>1) = {p1}");
        assert!((p2 - 0.0455).abs() < 0.0015, "P(|x|>2) = {p2}");
        assert!((p3 - 0.0027).abs() < 0.0004, "P(|x|>3) = {p3}");
    }

    #[test]
    fn frozen_tables_follow_the_recurrence() {
        let mut f = libm::exp(-0.5 * TAIL_START * TAIL_START);
        let mut x = [0.0; LAYERS + 1];
        x[0] = LAYER_AREA / f;
        x[1] = TAIL_START;
        for i in 2..LAYERS {
            x[i] = libm::sqrt(-2.0 * libm::log(LAYER_AREA / x[i - 1] + f));
            f = libm::exp(-0.5 * x[i] * x[i]);
        }
        for (i, expected) in x.iter().enumerate() {
            assert!(
                (layer_x(i) - expected).abs() <= 1e-13 * expected.max(1.0),
                "x[{i}]"
            );
        }
        for i in 0..LAYERS {
            assert!(
                (layer_ratio(i) - x[i + 1] / x[i]).abs() < 1e-13,
                "ratio[{i}]"
            );
        }
    }

    #[test]
    fn zero_std_draws_nothing() {
        let mut a = stream(1, Purpose::Sonar, 0);
        let mut b = stream(1, Purpose::Sonar, 0);
        assert_eq!(gaussian(&mut a, 0.0), 0.0);
        assert_eq!(a.next_u64(), b.next_u64());
    }
}
