"""A reader and a small evaluator for the udev rules the package ships (udev/*.rules), so that a test can
check each line as udev would read it and see which stable names a given device gets, without a udev
daemon or root. It knows the subset of udev(7) the package uses: match keys (==, !=), assignment keys
(=, +=, :=), GOTO and LABEL, and shell-glob values. ROS-free.
"""
import fnmatch
import re
from collections import namedtuple

# Keys that compare (with == or !=) and keys that assign (=, +=, :=), as udev(7) defines them; a key
# with an {attribute} part is written here without it. ENV is both.
MATCH_KEYS = {'ACTION', 'DEVPATH', 'KERNEL', 'KERNELS', 'SUBSYSTEM', 'SUBSYSTEMS', 'DRIVER', 'DRIVERS',
              'ATTR', 'ATTRS', 'ENV', 'TAG', 'TAGS', 'PROGRAM', 'RESULT', 'TEST', 'SYMLINK', 'NAME'}
ASSIGN_KEYS = {'ENV', 'SYMLINK', 'MODE', 'GROUP', 'OWNER', 'TAG', 'RUN', 'GOTO', 'LABEL', 'NAME', 'ATTR',
               'OPTIONS', 'IMPORT'}
ATTRIBUTE_KEYS = {'ATTR', 'ATTRS', 'ENV', 'TEST', 'IMPORT'}
MATCH_OPERATORS = ('==', '!=')
ASSIGN_OPERATORS = ('=', '+=', ':=', '-=')

Term = namedtuple('Term', 'key attribute operator value')
Rule = namedtuple('Rule', 'line_number terms')

_TERM = re.compile(r'\s*(?P<key>[A-Z_]+)(?:\{(?P<attribute>[^}]+)\})?\s*(?P<operator>==|!=|\+=|-=|:=|=)\s*'
                   r'"(?P<value>[^"]*)"\s*(?P<end>,|$)')


class RuleError(ValueError):
    pass


def parse_line(text, line_number=0):
    """The terms of one rule line; None for a blank or comment line. Raises RuleError naming what is wrong."""
    stripped = text.strip()
    if not stripped or stripped.startswith('#'):
        return None
    terms = []
    position = 0
    while position < len(stripped):
        match = _TERM.match(stripped, position)
        if match is None:
            raise RuleError('line %d: cannot read a KEY{attribute}=="value" term at column %d: %r' %
                            (line_number, position + 1, stripped[position:]))
        term = Term(match.group('key'), match.group('attribute'), match.group('operator'), match.group('value'))
        _check_term(term, line_number)
        terms.append(term)
        position = match.end()
        if match.group('end') == ',' and position >= len(stripped):
            raise RuleError('line %d: ends with a comma' % line_number)
    return Rule(line_number, tuple(terms))


def _check_term(term, line_number):
    where = 'line %d: %s' % (line_number, term.key)
    if term.operator in MATCH_OPERATORS and term.key not in MATCH_KEYS:
        raise RuleError('%s is not a key udev compares' % where)
    if term.operator in ASSIGN_OPERATORS and term.key not in ASSIGN_KEYS:
        raise RuleError('%s is not a key udev assigns (did you mean ==?)' % where)
    if (term.attribute is not None) != (term.key in ATTRIBUTE_KEYS):
        raise RuleError('%s %s an {attribute}' % (where, 'takes' if term.key in ATTRIBUTE_KEYS else 'takes no'))
    if term.key == 'MODE' and not re.match(r'^0[0-7]{3}$', term.value):
        raise RuleError('%s: %r is not an octal mode like 0660' % (where, term.value))


def parse(text):
    """Every rule of a rules file, in order."""
    rules = []
    for number, line in enumerate(text.splitlines(), 1):
        rule = parse_line(line, number)
        if rule is not None:
            rules.append(rule)
    return rules


class Device(object):
    """What a rule sees of a device: its kernel name, subsystem, action, and the attributes of it and its
    parents (ATTRS); env is what earlier rules set."""

    def __init__(self, kernel, subsystem='tty', attributes=None, action='add'):
        self.kernel = kernel
        self.subsystem = subsystem
        self.action = action
        self.attributes = dict(attributes or {})
        self.env = {}
        self.symlinks = []
        self.mode = None
        self.group = None

    def value_of(self, term):
        if term.key in ('KERNEL', 'KERNELS'):
            return self.kernel
        if term.key in ('SUBSYSTEM', 'SUBSYSTEMS'):
            return self.subsystem
        if term.key == 'ACTION':
            return self.action
        if term.key in ('ATTR', 'ATTRS'):
            return self.attributes.get(term.attribute)
        if term.key == 'ENV':
            return self.env.get(term.attribute, '')
        raise RuleError('line: %s is not evaluated here' % term.key)


def _matches(term, device):
    value = device.value_of(term)
    found = value is not None and any(fnmatch.fnmatchcase(value, p) for p in term.value.split('|'))
    return found if term.operator == '==' else not found


def apply(rule_files, device):
    """Runs the rules (a list of parsed files, in udev's order: by file name) on a device; returns it with
    env, symlinks, mode and group as udev would leave them."""
    for rules in rule_files:
        skip_to = None
        for rule in rules:
            labels = [t.value for t in rule.terms if t.key == 'LABEL']
            if skip_to is not None:
                if skip_to in labels:
                    skip_to = None
                continue
            matches = [t for t in rule.terms if t.operator in MATCH_OPERATORS]
            if not all(_matches(t, device) for t in matches):
                continue
            for term in rule.terms:
                if term.operator not in ASSIGN_OPERATORS:
                    continue
                if term.key == 'ENV':
                    device.env[term.attribute] = term.value
                elif term.key == 'SYMLINK':
                    device.symlinks += term.value.split() if term.operator == '+=' else []
                    if term.operator in ('=', ':='):
                        device.symlinks = term.value.split()
                elif term.key == 'MODE':
                    device.mode = term.value
                elif term.key == 'GROUP':
                    device.group = term.value
                elif term.key == 'GOTO':
                    skip_to = term.value
    return device


def symlinks_made(rules):
    """Every name a SYMLINK+= term of the rules can produce."""
    return {name for rule in rules for term in rule.terms
            if term.key == 'SYMLINK' and term.operator in ASSIGN_OPERATORS for name in term.value.split()}
