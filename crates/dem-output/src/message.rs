//! One line for an error and its causes, as dem prints it and writes it into results tables.

/// An error and its causes, `a: b: c`, each cause left out when the message before already says it (a
/// wrapper that prints its source used to repeat it: `…has blown up: sphere 0 … has blown up`).
///
/// ```
/// use std::io;
/// #[derive(Debug, thiserror::Error)]
/// #[error("cannot read scene.ron")]
/// struct Read(#[source] io::Error);
/// let error = Read(io::Error::new(io::ErrorKind::NotFound, "no such file"));
/// assert_eq!(dem_output::message(&error), "cannot read scene.ron: no such file");
/// ```
pub fn message(error: &(dyn std::error::Error + 'static)) -> String {
    let mut text = String::new();
    let mut cause = Some(error);
    while let Some(error) = cause {
        let part = error.to_string();
        cause = error.source();
        if text.contains(&part) {
            continue;
        }
        if !text.is_empty() {
            text.push_str(": ");
        }
        text.push_str(&part);
    }
    text
}
