# The two README commands. Both set up what they need on a fresh machine (see .ci/setup).
.PHONY: demo test setup lint

demo:
	@bash .ci/setup
	@if [ -n "$$DISPLAY$$WAYLAND_DISPLAY" ]; then \
		.venv/bin/xframe view demo; \
	else \
		echo "no display: rendering the demo offscreen"; \
		.venv/bin/xframe capture demo --out out/demo.png --size 1280x720 --time 1; \
	fi

test:
	@bash .ci/setup --xvfb
	@if [ -n "$$DISPLAY" ]; then \
		.venv/bin/python -m pytest $(PYTEST_ARGS); \
	else \
		xvfb-run -a -s "-screen 0 1280x1024x24" .venv/bin/python -m pytest $(PYTEST_ARGS); \
	fi

lint:
	@.venv/bin/ruff check engine apps tests
