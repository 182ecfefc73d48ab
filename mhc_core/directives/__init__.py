"""Masked motion directives (q_hat_{1:L}, I): the controller's only input about the task."""
from mhc_core.directives.layout import LAYOUT, DirectiveLayout  # noqa: F401
from mhc_core.directives.directive import Directive, DirectiveError  # noqa: F401
