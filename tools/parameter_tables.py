#!/usr/bin/env python3
"""The parameter reference tables of docs/, generated from the code that reads the parameters.

The C++ nodes' loaders (`readDouble(source, "name", default, minimum, maximum)` and the like, each
default an options struct's member initialiser or a literal) and the Python drivers' `load_parameters`
(run on a ParameterReader that records what it is asked) are the only place a name, its default and its
accepted range are written; this writes them between the markers

    <!-- BEGIN GENERATED parameters: TABLE (tools/parameter_tables.py) -->
    <!-- END GENERATED parameters: TABLE -->

in the docs pages. `--check` (what the test runs) changes nothing and fails when a page is not what the
code gives.
"""
import argparse
import difflib
import os
import re
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..'))
_SOURCES = os.path.join(ROOT, 'src', 'ros')
_HEADERS = os.path.join(ROOT, 'include', 'wheelchair_localization')
_CHAIR_HEADERS = sorted(os.path.join(_HEADERS, 'chair', name) for name in os.listdir(os.path.join(_HEADERS, 'chair')))
# Each C++ loader, and the headers whose structs' member initialisers are its defaults.
LOADERS = {
    'ekf_node': (os.path.join(_SOURCES, 'ekf_parameters.cpp'),
                 [os.path.join(_HEADERS, 'ros', 'ekf_parameters.h'),
                  os.path.join(_HEADERS, 'filter', 'process_noise.h')]),
    'wheelchair_model': (os.path.join(_SOURCES, 'chair_model_parameters.cpp'), _CHAIR_HEADERS),
    'navsat_transform_node': (os.path.join(_SOURCES, 'navsat_parameters.cpp'),
                              [os.path.join(_HEADERS, 'ros', 'navsat_parameters.h')]),
}
BEGIN = '<!-- BEGIN GENERATED parameters: %s (tools/parameter_tables.py) -->'
END = '<!-- END GENERATED parameters: %s -->'

# Expressions a loader passes that are not literals, as a reader of the docs should see them.
NAMED_VALUES = {
    'kInf': 'inf', 'inf': 'inf', '-kInf': '-inf', 'max': 'max double', 'M_PI': 'pi', '-M_PI': '-pi',
    '2.0 * M_PI': '2 pi', '-2.0 * M_PI': '-2 pi', '1.0 / p.frequency_hz': '1 / frequency',
    'p.odom_frame': 'odom_frame', 'std::numeric_limits<double>::max()': 'max double',
    'EventLoop::kNetworkThread': 'network_thread', 'EventLoop::kRoscpp': 'roscpp',
}


def read(path):
    with open(path) as source:
        return source.read()


def member_initialisers(headers):
    """Member name -> its initialiser, over the headers of the structs a loader fills."""
    values = {}
    for header in headers:
        text = read(header)
        for member, value in re.findall(r'\b(?:double|bool|int|std::string|EventLoop) (\w+) = ([^;]+);', text):
            values.setdefault(member, value.strip())
        for member in re.findall(r'\bstd::string (\w+);', text):
            values.setdefault(member, '""')  # an empty string
    return values


def call_arguments(text, start):
    """The top-level arguments of the call whose '(' is at text[start]."""
    depth, arguments, current = 0, [], ''
    for index in range(start, len(text)):
        char = text[index]
        if char == '(':
            depth += 1
            if depth == 1:
                continue
        elif char == ')':
            depth -= 1
            if depth == 0:
                arguments.append(current.strip())
                return arguments
        elif char == ',' and depth == 1:
            arguments.append(current.strip())
            current = ''
            continue
        current += char
    raise ValueError('unbalanced call at %d' % start)


def shown(expression, initialisers, target=None):
    """How a default (or bound) expression reads in the docs; `target` is the member the loader assigns, whose
    own initialiser an expression naming it stands for."""
    expression = ' '.join(expression.split())
    member = expression.split('.')[-1]
    if '.' in expression and member == target and member in initialisers:
        return shown(initialisers[member], initialisers)
    if expression in NAMED_VALUES:
        return NAMED_VALUES[expression]
    if '.' in expression and member in initialisers:
        return shown(initialisers[member], initialisers)
    if re.match(r'^"[^"]*"$', expression):
        return expression[1:-1] or '(empty)'
    return expression


def cpp_rows(path, headers, sensor_prefix='<sensor>'):
    """(name, type, default, accepted) of every parameter a C++ loader reads; `headers` hold the structs whose
    member initialisers are its defaults."""
    text, initialisers = read(path), member_initialisers(headers)
    rows = []
    readers = 'Double|Bool|String|Int|DoubleList|BoolList|StateMatrix|EventLoop'
    for match in re.finditer(r'\bread(%s)\(source,' % readers, text):
        kind = match.group(1)
        arguments = call_arguments(text, match.end() - len('source,') - 1)
        statement = re.split(r'[;{}]', text[:match.start()])[-1]
        assigned = re.search(r'([\w.]+)\s*=\s*$', statement)
        target = assigned.group(1).split('.')[-1] if assigned else None
        name_expression = arguments[1]
        name_match = re.match(r'^(?:n \+ )?"(\w+)"$', name_expression)
        if not name_match:
            if re.match(r'^n$', name_expression):
                rows.append((sensor_prefix, 'string', '(required)', 'a topic'))
            continue
        name = (sensor_prefix if name_expression.startswith('n + ') else '') + name_match.group(1)
        if kind in ('Double', 'Int'):
            default = shown(arguments[2], initialisers, target)
            accepted = '[%s, %s]' % (shown(arguments[3], initialisers), shown(arguments[4], initialisers))
            rows.append((name, 'double' if kind == 'Double' else 'int', default, accepted))
        elif kind == 'Bool':
            rows.append((name, 'bool', shown(arguments[2], initialisers, target), 'true, false'))
        elif kind == 'String':
            rows.append((name, 'string', shown(arguments[2], initialisers, target), 'a string'))
        elif kind == 'EventLoop':
            default = shown(arguments[2], initialisers, target)
            rows.append((name, 'string', default, 'network_thread, roscpp'))
        elif kind == 'BoolList':
            rows.append((name, 'bool list', '(required)', '15 booleans'))
        elif kind == 'StateMatrix':
            rows.append((name, 'double list', "robot_localization's", '15 (diagonal) or 225 numbers'))
        else:
            rows.append((name, 'double list', '(none)', 'a list of numbers'))
    seen, unique = set(), []
    for row in rows:
        if row[0] not in seen:
            seen.add(row[0])
            unique.append(row)
    return unique


class RecordingReader(object):
    """A ParameterReader that answers every question with its default and writes down what it was asked."""

    def __init__(self):
        from wheelchair_localization.parameters import ParameterReader
        self.reader = ParameterReader(lambda name, default: default)
        self.rows = []

    @staticmethod
    def _number_range(minimum, maximum, exclusive_minimum, integer):
        form = '%d' if integer else '%g'
        low = '(' if exclusive_minimum else '['
        return '%s%s, %s]' % (low, '-inf' if minimum is None else form % minimum,
                              'inf' if maximum is None else form % maximum)

    def number(self, name, default, minimum=None, maximum=None, exclusive_minimum=False, integer=False):
        self.rows.append(('~' + name, 'int' if integer else 'double', ('%d' if integer else '%g') % default,
                          self._number_range(minimum, maximum, exclusive_minimum, integer)))
        return self.reader.number(name, default, minimum, maximum, exclusive_minimum, integer)

    def text(self, name, default, allow_empty=False):
        accepted = 'a string' if allow_empty else 'a non-empty string'
        self.rows.append(('~' + name, 'string', default or '(empty)', accepted))
        return self.reader.text(name, default, allow_empty)

    def frame_id(self, name, default):
        self.rows.append(('~' + name, 'string', default, 'a tf2 frame id'))
        return self.reader.frame_id(name, default)

    def boolean(self, name, default):
        self.rows.append(('~' + name, 'bool', 'true' if default else 'false', 'true, false'))
        return self.reader.boolean(name, default)

    def baud(self, name, default):
        self.rows.append(('~' + name, 'int', '%d' % default, 'a standard baud rate'))
        return self.reader.baud(name, default)

    def choice(self, name, default, choices):
        self.rows.append(('~' + name, 'string', str(default), ', '.join(str(c) for c in choices)))
        return self.reader.choice(name, default, choices)


def driver_rows(module_name):
    import importlib
    module = importlib.import_module('wheelchair_localization.drivers.' + module_name)
    recording = RecordingReader()
    module.load_parameters(recording)
    return recording.rows


def markdown(rows):
    lines = ['| parameter | type | default | accepted |', '|---|---|---|---|']
    lines += ['| `%s` | %s | %s | %s |' % row for row in rows]
    return '\n'.join(lines)


def tables():
    """page -> [(table name, markdown)]."""
    return {
        'ekf_node.md': [('ekf_node', markdown(cpp_rows(*LOADERS['ekf_node'])))],
        'wheelchair_model.md': [('wheelchair_model', markdown(cpp_rows(*LOADERS['wheelchair_model'])))],
        'navsat_transform_node.md': [('navsat_transform_node',
                                      markdown(cpp_rows(*LOADERS['navsat_transform_node'])))],
        'drivers.md': [('encoder_odometry', markdown(driver_rows('encoder_odometry_node'))),
                       ('orientus_driver', markdown(driver_rows('orientus_node'))),
                       ('nmea_gps_driver', markdown(driver_rows('nmea_gps_node')))],
    }


def generated(page_text, name, table):
    begin, end = BEGIN % name, END % name
    if begin not in page_text or end not in page_text:
        raise ValueError('no markers for table %s' % name)
    head, rest = page_text.split(begin, 1)
    tail = rest.split(end, 1)[1]
    return head + begin + '\n' + table + '\n' + end + tail


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--check', action='store_true', help='change nothing; fail if a page differs')
    parser.add_argument('--docs', default=os.path.join(ROOT, 'docs'), help='the docs directory (default: ours)')
    args = parser.parse_args(argv)
    stale = []
    for page, page_tables in sorted(tables().items()):
        path = os.path.join(args.docs, page)
        before = read(path)
        after = before
        for name, table in page_tables:
            after = generated(after, name, table)
        if after == before:
            continue
        if args.check:
            stale.append(page)
            sys.stdout.writelines(difflib.unified_diff(before.splitlines(True), after.splitlines(True),
                                                       'docs/' + page, 'docs/%s (from the code)' % page))
        else:
            with open(path, 'w') as out:
                out.write(after)
            print('wrote docs/%s' % page)
    if stale:
        print('stale parameter tables in %s: run tools/parameter_tables.py' % ', '.join(stale))
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
