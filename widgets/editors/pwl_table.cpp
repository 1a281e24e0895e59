#include "widgets/editors/pwl_table.h"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include <cmath>
#include <set>

#include "widgets/editors/number_edit.h"

namespace sma::ui {

PwlTable::PwlTable(QWidget* parent) : QWidget(parent), table_(new QTableWidget(0, 2, this)) {
    table_->setHorizontalHeaderLabels({tr("t (s)"), tr("V (V)")});
    table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    table_->verticalHeader()->setDefaultSectionSize(22);
    table_->setSelectionBehavior(QAbstractItemView::SelectRows);
    add_ = new QPushButton(tr("Add point"), this);
    remove_ = new QPushButton(tr("Remove"), this);
    add_->setToolTip(tr("Insert a point after the selected one (or at the end)"));
    auto* buttons = new QHBoxLayout;
    buttons->addWidget(add_);
    buttons->addWidget(remove_);
    buttons->addStretch();
    auto* lay = new QVBoxLayout(this);
    lay->setContentsMargins(0, 0, 0, 0);
    lay->addWidget(table_);
    lay->addLayout(buttons);
    connect(add_, &QPushButton::clicked, this, &PwlTable::addRow);
    connect(remove_, &QPushButton::clicked, this, &PwlTable::removeRows);
    connect(table_, &QTableWidget::itemChanged, this, [this] {
        if (!filling_) emit edited();
    });
}

int PwlTable::rowCount() const { return table_->rowCount(); }

void PwlTable::setPoints(const std::vector<std::pair<double, double>>& pts) {
    filling_ = true;
    table_->setRowCount(int(pts.size()));
    for (int r = 0; r < int(pts.size()); ++r) {
        table_->setItem(r, 0, new QTableWidgetItem(NumberEdit::format(pts[std::size_t(r)].first)));
        table_->setItem(r, 1, new QTableWidgetItem(NumberEdit::format(pts[std::size_t(r)].second)));
    }
    setReadOnly(readOnly_);
    filling_ = false;
}

std::vector<std::pair<double, double>> PwlTable::points() const {
    std::vector<std::pair<double, double>> out;
    for (int r = 0; r < table_->rowCount(); ++r) {
        double t = NAN, v = NAN;
        if (auto* it = table_->item(r, 0)) NumberEdit::parse(it->text(), t);
        if (auto* it = table_->item(r, 1)) NumberEdit::parse(it->text(), v);
        out.emplace_back(t, v);
    }
    return out;
}

void PwlTable::setReadOnly(bool ro) {
    readOnly_ = ro;
    table_->setEditTriggers(ro ? QAbstractItemView::NoEditTriggers : QAbstractItemView::AllEditTriggers);
    add_->setVisible(!ro);
    remove_->setVisible(!ro);
}

void PwlTable::addRow() {
    const int sel = table_->currentRow();
    const int r = sel >= 0 ? sel + 1 : table_->rowCount();
    auto pts = points();
    double t = 0, v = 0;
    if (r > 0 && r - 1 < int(pts.size())) {
        t = pts[std::size_t(r - 1)].first + 1.0;
        v = pts[std::size_t(r - 1)].second;
        if (r < int(pts.size())) t = 0.5 * (pts[std::size_t(r - 1)].first + pts[std::size_t(r)].first);
    }
    filling_ = true;
    table_->insertRow(r);
    table_->setItem(r, 0, new QTableWidgetItem(NumberEdit::format(t)));
    table_->setItem(r, 1, new QTableWidgetItem(NumberEdit::format(v)));
    filling_ = false;
    table_->setCurrentCell(r, 0);
    emit edited();
}

void PwlTable::removeRows() {
    std::set<int> rows;
    for (auto* it : table_->selectedItems()) rows.insert(it->row());
    if (rows.empty() && table_->currentRow() >= 0) rows.insert(table_->currentRow());
    for (auto it = rows.rbegin(); it != rows.rend(); ++it) table_->removeRow(*it);
    if (!rows.empty()) emit edited();
}

} // namespace sma::ui
