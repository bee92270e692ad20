//! Error scopes: wgpu reports validation, out-of-memory and internal errors into these instead
//! of panicking, and [`error_text`] puts a wgpu error in words.

/// The error scopes around a piece of work: internal, out-of-memory, validation (innermost).
pub(super) struct Scopes(Vec<wgpu::ErrorScopeGuard>);

impl Scopes {
    /// Pushes the three scopes on `device`.
    pub(super) fn push(device: &wgpu::Device) -> Scopes {
        Scopes(vec![
            device.push_error_scope(wgpu::ErrorFilter::Internal),
            device.push_error_scope(wgpu::ErrorFilter::OutOfMemory),
            device.push_error_scope(wgpu::ErrorFilter::Validation),
        ])
    }

    /// Pops all three (innermost first) and returns the first error, if any.
    pub(super) fn pop(mut self) -> Option<String> {
        let mut first = None;
        while let Some(scope) = self.0.pop() {
            if let Some(e) = pollster::block_on(scope.pop()) {
                first.get_or_insert_with(|| error_text(&e));
            }
        }
        first
    }
}

impl Drop for Scopes {
    /// An early return drops the guards: pop them innermost first too, as wgpu requires.
    fn drop(&mut self) {
        while let Some(scope) = self.0.pop() {
            drop(scope);
        }
    }
}

/// A wgpu error with its whole `source()` chain (its `Display` alone says only
/// "Validation Error").
pub(crate) fn error_text(e: &wgpu::Error) -> String {
    let mut text = e.to_string();
    let mut source = std::error::Error::source(e);
    while let Some(s) = source {
        let s_text = s.to_string();
        if !text.contains(&s_text) {
            text.push_str(": ");
            text.push_str(&s_text);
        }
        source = s.source();
    }
    text
}
