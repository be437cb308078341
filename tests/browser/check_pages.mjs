// check_pages.mjs - opens report pages in headless Chromium from file:// as a person would and
// checks what they see: no console error or failed load, every image decoded, every local link
// resolving to a file; writes a full-page screenshot of each page and, per page, the text of
// its tables (for the caller to compare with the store). Exit status 1 on any problem.
//   node check_pages.mjs OUTDIR PAGE.html ...
import { chromium } from 'playwright-core';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const [outdir, ...pages] = process.argv.slice(2);
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
         '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
let bad = 0;
const fail = (page, msg) => { bad++; console.log(`FAIL ${page}: ${msg}`); };
for (const file of pages) {
  const name = path.basename(file, '.html');
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 900 } });
  const page = await ctx.newPage();
  const problems = [];
  page.on('console', m => { if (m.type() === 'error') problems.push('console: ' + m.text()); });
  page.on('pageerror', e => problems.push('page error: ' + e.message));
  page.on('requestfailed', r => problems.push('failed to load ' + r.url()));
  page.on('request', r => {
    if (!r.url().startsWith('file:') && !r.url().startsWith('data:'))
      problems.push('asks the network for ' + r.url());
  });
  await page.goto(pathToFileURL(path.resolve(file)).href, { waitUntil: 'load' });
  problems.forEach(p => fail(file, p));
  const imgs = await page.$$eval('img', els => els.map(i => ({
    src: i.getAttribute('src'), ok: i.complete && i.naturalWidth > 0 })));
  imgs.filter(i => !i.ok).forEach(i => fail(file, 'image does not show: ' + i.src));
  const links = await page.$$eval('a[href]', els => els.map(a => a.href));
  for (const href of links) {
    const u = new URL(href);
    if (u.protocol !== 'file:') { fail(file, 'link leaves the file system: ' + href); continue; }
    const target = fileURLToPath(u.href.split('#')[0]);
    if (!fs.existsSync(target)) { fail(file, 'link to a missing file: ' + href); continue; }
    if (u.hash && target.endsWith('.html')) {
      const id = decodeURIComponent(u.hash.slice(1));
      const html = fs.readFileSync(target, 'utf8');
      if (!html.includes(`id="${id}"`)) fail(file, 'link to a missing anchor: ' + href);
    }
  }
  const tables = await page.$$eval('table', ts => ts.map(t => Array.from(t.rows).map(
    r => Array.from(r.cells).map(c => c.innerText.trim()))));
  fs.writeFileSync(path.join(outdir, name + '.tables.json'), JSON.stringify(tables));
  await page.screenshot({ path: path.join(outdir, name + '.png'), fullPage: true });
  console.log(`ok   ${file}: ${imgs.length} images, ${links.length} links, ${tables.length} tables`);
  await ctx.close();
}
await browser.close();
process.exit(bad ? 1 : 0);
