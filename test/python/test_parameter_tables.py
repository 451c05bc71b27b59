"""The parameter reference tables in docs/ are what the code reads (tools/parameter_tables.py), and the
README leads to every docs page."""
import importlib.util
import os
import re
import shutil

ROOT = os.path.join(os.path.dirname(__file__), '..', '..')
DOCS = os.path.join(ROOT, 'docs')


def tables_tool():
    path = os.path.join(ROOT, 'tools', 'parameter_tables.py')
    spec = importlib.util.spec_from_file_location('parameter_tables', path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_generated_tables_are_the_codes(capsys):
    assert tables_tool().main(['--check']) == 0, capsys.readouterr().out


def test_a_table_that_disagrees_with_the_code_fails_the_check(tmp_path, capsys):
    docs = tmp_path / 'docs'
    shutil.copytree(DOCS, str(docs))
    page = docs / 'drivers.md'
    text = page.read_text()
    assert '| `~baud` | int | 4800 |' in text
    page.write_text(text.replace('| `~baud` | int | 4800 |', '| `~baud` | int | 9600 |'))
    assert tables_tool().main(['--check', '--docs', str(docs)]) == 1
    assert '9600' in capsys.readouterr().out


def test_the_tables_cover_every_parameter_a_loader_reads():
    tool = tables_tool()
    chair = [row[0] for row in tool.cpp_rows(*tool.LOADERS['wheelchair_model'])]
    assert len(chair) >= 45
    assert 'compass_correlation_length' in chair
    ekf = dict((row[0], row) for row in tool.cpp_rows(*tool.LOADERS['ekf_node']))
    assert ekf['frequency'][2:] == ('30.0', '[1e-3, 10000.0]')
    assert ekf['<sensor>_config'][1] == 'bool list'


def markdown_links(path):
    with open(path) as page:
        return re.findall(r'\]\(([^)#\s]+)(?:#[^)]*)?\)', page.read())


def test_the_readme_is_short_and_leads_to_every_docs_page():
    readme = os.path.join(ROOT, 'README.md')
    with open(readme) as source:
        assert len(source.read().splitlines()) < 200
    linked = set(os.path.normpath(link) for link in markdown_links(readme))
    pages = [os.path.relpath(os.path.join(directory, name), ROOT)
             for directory, _, names in os.walk(DOCS) for name in names if name.endswith('.md')]
    assert len(pages) >= 10
    missing = sorted(page for page in pages if os.path.normpath(page) not in linked)
    assert not missing, 'README.md does not link %s' % missing


def test_every_relative_link_in_the_docs_resolves():
    broken = []
    for directory, _, names in list(os.walk(DOCS)) + [(ROOT, None, ['README.md'])]:
        for name in names:
            if not name.endswith('.md'):
                continue
            path = os.path.join(directory, name)
            for link in markdown_links(path):
                if '://' not in link and not os.path.exists(os.path.join(directory, link)):
                    broken.append('%s: %s' % (os.path.relpath(path, ROOT), link))
    assert not broken, broken
