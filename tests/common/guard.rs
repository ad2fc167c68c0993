//! Goldens and snapshots never rewrite themselves on CI: with `CI` set, asking a test to
//! update its expected files (`UPDATE_GOLDEN`, `UPDATE_SNAPSHOTS`) fails it with a message
//! instead. A regenerated golden or snapshot is made locally and named, each file with
//! its reason, in the commit that changes it.

/// Whether the update variable `var` asks for an update (as egui_kittest reads
/// `UPDATE_SNAPSHOTS`: unset, `0`, `false`, `no` or `off` do not), read through `env`.
///
/// # Errors
/// The update asked for while `CI` is set (to anything but `0`/`false`), with what to do.
pub fn update_requested_in(
    var: &str,
    env: impl Fn(&str) -> Option<String>,
) -> Result<bool, String> {
    let on = |v: Option<String>| {
        v.is_some_and(|v| !matches!(v.trim(), "" | "0" | "false" | "no" | "off"))
    };
    let update = on(env(var));
    if update && on(env("CI")) {
        return Err(format!(
            "{var} is set on CI (CI is set): expected files are never rewritten on CI. \
             Regenerate them locally with {var}=1 and name each file and why in the commit."
        ));
    }
    Ok(update)
}

/// [`update_requested_in`] of the process environment; panics with its message on CI.
#[must_use]
pub fn update_requested(var: &str) -> bool {
    update_requested_in(var, |k| std::env::var(k).ok()).unwrap_or_else(|e| panic!("{e}"))
}
