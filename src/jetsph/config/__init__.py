"""Run-config loading and validation: YAML in, a checked dict with defaults filled in out;
:func:`overlay` merges configs at every depth."""

from jetsph.config.overlay import overlay
from jetsph.config.schema import RUN_SCHEMA
from jetsph.config.validation import ConfigError, load_config, validate_config

__all__ = ["RUN_SCHEMA", "ConfigError", "load_config", "overlay", "validate_config"]
