//! The files the commands read by path: any text file, the Bode template and the spec
//! limits.

use std::path::Path;

use super::failure::Failure;
use crate::analysis::dynamics::templates::Template;
use crate::io::templates::TemplateChoice;

/// A file's text.
pub(super) fn read_file(path: &Path) -> Result<String, Failure> {
    Ok(crate::io::read_text(path)?)
}

/// The template of `--template FILE`, or the shipped one.
pub(super) fn load_template(path: Option<&Path>) -> Result<Template, Failure> {
    Ok(crate::io::templates::load(&template_choice(path))?)
}

/// The limits of `--spec FILE`, or the SPEC's.
pub(super) fn load_limits(path: Option<&Path>) -> Result<crate::analysis::SpecLimits, Failure> {
    Ok(match path {
        Some(p) => crate::io::limits::load_file(p)?,
        None => crate::analysis::SpecLimits::default(),
    })
}

/// The template of `--template FILE`, or the shipped one.
#[must_use]
pub fn template_choice(path: Option<&Path>) -> TemplateChoice {
    path.map_or(TemplateChoice::Shipped, |p| {
        TemplateChoice::File(p.to_path_buf())
    })
}
