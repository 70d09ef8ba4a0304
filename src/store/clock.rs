//! The clock behind SPARQL's NOW(), for oxsdatatypes' `custom-now` feature.
//!
//! oxigraph reads the current time for every query and update it evaluates, NOW() or not, and
//! oxsdatatypes turns the seconds since 1970 into a date by adding days month by month (~600
//! steps today): about half the fixed cost of an evaluation. Handing it the same instant as whole
//! months plus the seconds into the month gives the same dateTime with at most one month's step.

use oxsdatatypes::{Decimal, Duration};

/// The current time as oxsdatatypes wants it: a duration since 1970-01-01T00:00:00Z.
#[unsafe(no_mangle)]
fn custom_ox_now() -> Duration {
    let since = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .expect("System time before UNIX epoch");
    since_epoch(since)
}

/// `since` as whole months from January 1970 and the seconds from the start of that month, so
/// that 1970-01-01T00:00:00Z plus the duration is the same instant as plus `since` in seconds.
pub fn since_epoch(since: std::time::Duration) -> Duration {
    let seconds = since.as_secs();
    let days = (seconds / 86_400) as i64;
    let (year, month, day) = civil_from_days(days);
    let months = (year - 1970) * 12 + (month - 1);
    let into_month = (day - 1) as u128 * 86_400 + u128::from(seconds % 86_400);
    let nanos = into_month * 1_000_000_000 + u128::from(since.subsec_nanos());
    Duration::new(
        months,
        Decimal::new(nanos as i128, 9).expect("the seconds of one month fit a decimal"),
    )
    .expect("months and seconds are both non-negative")
}

/// The proleptic Gregorian (year, month 1-12, day 1-31) of a count of days since 1970-01-01, by
/// Howard Hinnant's civil-from-days algorithm ("chrono-Compatible Low-Level Date Algorithms").
fn civil_from_days(days: i64) -> (i64, i64, i64) {
    // Days from 0000-03-01, in 400-year eras of 146,097 days; a year runs March to February so
    // the leap day ends it.
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let day_of_era = z.rem_euclid(146_097);
    let year_of_era =
        (day_of_era - day_of_era / 1_460 + day_of_era / 36_524 - day_of_era / 146_096) / 365;
    let day_of_year = day_of_era - (365 * year_of_era + year_of_era / 4 - year_of_era / 100);
    let shifted_month = (5 * day_of_year + 2) / 153;
    let day = day_of_year - (153 * shifted_month + 2) / 5 + 1;
    let month = if shifted_month < 10 {
        shifted_month + 3
    } else {
        shifted_month - 9
    };
    let year = year_of_era + era * 400 + i64::from(month <= 2);
    (year, month, day)
}

#[cfg(test)]
mod tests {
    use super::*;
    use oxsdatatypes::{DateTime, DayTimeDuration};
    use std::str::FromStr;

    /// The instant as oxsdatatypes computes it without this clock: the epoch plus seconds.
    fn slow(since: std::time::Duration) -> DateTime {
        DateTime::from_str("1970-01-01T00:00:00Z")
            .unwrap()
            .checked_add_day_time_duration(DayTimeDuration::try_from(since).unwrap())
            .unwrap()
    }

    fn fast(since: std::time::Duration) -> DateTime {
        DateTime::from_str("1970-01-01T00:00:00Z")
            .unwrap()
            .checked_add_duration(since_epoch(since))
            .unwrap()
    }

    #[test]
    fn months_and_seconds_give_the_same_instant() {
        let day = 86_400u64;
        // Every day from 1970 to 2199 (leap days, month and year ends; 2000 is a leap year, 2100
        // is not), at its first and last second.
        let instants = (0..84_000u64).flat_map(|d| [d * day, d * day + day - 1]);
        for seconds in instants {
            let since = std::time::Duration::new(seconds, 123_456_789);
            assert_eq!(
                fast(since).to_string(),
                slow(since).to_string(),
                "{seconds} s after the epoch"
            );
        }
    }

    #[test]
    fn sparql_now_is_the_current_time() {
        let before = DateTime::now();
        let store = oxigraph::store::Store::new().unwrap();
        let results = oxigraph::sparql::SparqlEvaluator::new()
            .parse_query("SELECT (NOW() AS ?now) {}")
            .unwrap()
            .on_store(&store)
            .execute()
            .unwrap();
        let oxigraph::sparql::QueryResults::Solutions(mut rows) = results else {
            panic!("a SELECT gives solutions");
        };
        let row = rows.next().unwrap().unwrap();
        let oxigraph::model::Term::Literal(now) = row.get("now").unwrap() else {
            panic!("NOW() is a literal");
        };
        let now = DateTime::from_str(now.value()).unwrap();
        let wall = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .unwrap();
        assert!(before <= now);
        let gap = slow(wall).checked_sub(now).unwrap();
        assert!(
            gap.as_seconds() >= 0.into() && gap.as_seconds() < 5.into(),
            "{gap}"
        );
    }
}
