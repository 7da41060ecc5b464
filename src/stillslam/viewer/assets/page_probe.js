// What a page drew, for a headless browser test: counters in <body>'s data attributes, script
// errors among them (uncaught exceptions, console.error, unhandled rejections). Shared by the
// viewer's page and report.html; loaded before their own scripts.
'use strict';

(() => {
  const body = document.body;
  const bump = (name) => { body.dataset[name] = String(Number(body.dataset[name] || 0) + 1); };
  window.addEventListener('error', () => bump('errors'));
  const consoleError = console.error.bind(console);
  console.error = (...args) => { bump('errors'); consoleError(...args); };
  window.addEventListener('unhandledrejection', () => bump('errors'));
  window.StillslamProbe = {
    bump,
    set: (name, value) => { body.dataset[name] = String(value); },
  };
})();
