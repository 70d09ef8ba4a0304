//! Failures of the engine itself, not of its input (exit status 1): a worker, a chart, an
//! encoder or a hull failing, or a state the engine's own callers should never reach. Any layer
//! may report one, so it depends on nothing.

/// A failure of the engine itself (exit status 1): a worker, a chart or an encoder failing, or a
/// state the engine's own callers should never reach.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum EngineError {
    /// A worker thread could not build its runner, after the same build had succeeded once.
    #[error("a worker failed to start: {message}")]
    Worker {
        /// The worker's error.
        message: String,
    },
    /// A protocol's block reaches past the objects perceived.
    #[error("protocol block {start}..{end} is beyond the {perceived} objects perceived")]
    BlockBeyondObjects {
        /// The block's first position.
        start: usize,
        /// One past its last position.
        end: usize,
        /// How many objects were perceived.
        perceived: usize,
    },
    /// A transfer was asked of a protocol with no blocks.
    #[error("a transfer needs at least one block of objects")]
    EmptyProtocol,
    /// A figure's curve runs on an outcome table, and none was given.
    #[error("figure curve '{curve}' needs an outcome table, and none was given")]
    NoTable {
        /// The curve's label.
        curve: String,
    },
    /// A grasp's quality could not be computed from its contacts.
    #[error("object <{iri}>, grasp {grasp}: grasp quality: {message}")]
    Quality {
        /// The object.
        iri: String,
        /// The grasp.
        grasp: String,
        /// The hull's error.
        message: String,
    },
    /// A chart could not be drawn.
    #[error("{figure}: cannot draw the chart: {message}")]
    Chart {
        /// The figure's name.
        figure: String,
        /// The drawing backend's error.
        message: String,
    },
    /// A CSV could not be encoded.
    #[error("{what} CSV: {message}")]
    Csv {
        /// Which CSV.
        what: &'static str,
        /// The encoder's error.
        message: String,
    },
}
